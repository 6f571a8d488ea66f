duration: 5
ik:
  gains: {K: 400, D: *damping}
