# expect: xi_below_one.yaml:4:29: key 'ik.damper.xi': value 0.5 is out of range
duration: 5
ik:
  damper: {omega_n: 20, xi: 0.5}
