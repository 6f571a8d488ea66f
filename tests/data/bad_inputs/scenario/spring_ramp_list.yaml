duration: 5
ik:
  spring: {ramp: [1, 2]}
