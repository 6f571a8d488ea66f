duration: 5
ik:
  spring: {force: strong}
