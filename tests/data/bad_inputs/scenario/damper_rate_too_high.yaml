duration: 5
ik:
  damper: {omega_n: 2000, xi: 1}
