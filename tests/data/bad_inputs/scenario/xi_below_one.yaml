duration: 5
ik:
  damper: {omega_n: 20, xi: 0.5}
