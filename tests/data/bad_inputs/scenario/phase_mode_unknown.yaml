duration: 5
phases:
  - {name: a, duration: 1, mode: relaxed}
  - {name: b}
