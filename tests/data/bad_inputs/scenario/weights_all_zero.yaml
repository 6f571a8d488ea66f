duration: 5
ik:
  weights: {smoothing: 0, posture: 0}
