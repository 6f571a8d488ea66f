duration: 5
phases:
  - {name: a, duration: 1, primary: {type: min_jerk}}
  - {name: b, primary: hold}
