# expect: nan_value.yaml:4:21: key 'ik.damper.omega_n': '.nan' is not a number
duration: 5
ik:
  damper: {omega_n: .nan}
