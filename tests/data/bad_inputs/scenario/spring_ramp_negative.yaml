duration: 5
ik:
  spring: {ramp: -0.5}
