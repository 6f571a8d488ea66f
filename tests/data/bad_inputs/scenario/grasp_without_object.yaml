duration: 5
phases:
  - {name: a, duration: 1, grasp: true}
  - {name: b}
