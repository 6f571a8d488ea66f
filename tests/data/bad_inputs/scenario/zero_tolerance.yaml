duration: 5
ik:
  tolerance:
    orientation_deg: 0
