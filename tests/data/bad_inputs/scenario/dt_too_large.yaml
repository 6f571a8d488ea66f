duration: 5
control:
  dt: 0.5
