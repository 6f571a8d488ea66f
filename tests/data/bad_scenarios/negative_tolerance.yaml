# expect: negative_tolerance.yaml:5:15: key 'ik.tolerance.position': value -0.01 is out of range
duration: 5
ik:
  tolerance:
    position: -0.01
