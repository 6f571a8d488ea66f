duration: 5
phases:
  - {name: a, duration: 1}
  - {name: b, measure: true}
