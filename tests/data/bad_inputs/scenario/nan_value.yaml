duration: 5
ik:
  damper: {omega_n: .nan}
