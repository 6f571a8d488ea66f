duration: 5
ik:
  method: weighted
  mode: task
