duration: 5
ik:
  tolerance:
    position: -0.01
