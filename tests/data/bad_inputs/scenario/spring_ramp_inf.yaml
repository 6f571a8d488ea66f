duration: 5
ik:
  spring: {ramp: .inf}
