duration: 5
phases:
  - {name: a, duration: 1, primary: hold}
  - {name: b, primary: {type: min_jerk, to: home}}
