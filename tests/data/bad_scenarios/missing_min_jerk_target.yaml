# expect: missing_min_jerk_target.yaml:4:37: key 'phases.0.primary': min_jerk needs 'to'
duration: 5
phases:
  - {name: a, duration: 1, primary: {type: min_jerk}}
  - {name: b, primary: hold}
