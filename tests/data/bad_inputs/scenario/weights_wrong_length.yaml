duration: 5
ik:
  weights: {task: [1, 1, 1]}
