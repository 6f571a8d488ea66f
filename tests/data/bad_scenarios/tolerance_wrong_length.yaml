# expect: tolerance_wrong_length.yaml:5:15: key 'ik.tolerance.position': expected a number or a list of 3 numbers
duration: 5
ik:
  tolerance:
    position: [0.01, 0.02]
