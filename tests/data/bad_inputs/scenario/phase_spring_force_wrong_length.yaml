duration: 5
phases:
  - {name: a, spring_force: [1, 2, 3]}
