# expect: zero_tolerance.yaml:5:22: key 'ik.tolerance.orientation_deg': value 0 is out of range
duration: 5
ik:
  tolerance:
    orientation_deg: 0
