duration: 5
ik:
  spring: {force: 1, stiffness: [100, 100, 0, 1, 1, 1]}
