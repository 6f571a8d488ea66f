# expect: phases_past_duration.yaml:4:25: key 'phases.0.duration': phases end at
duration: 5
phases:
  - {name: a, duration: 6, primary: hold}
  - {name: b, primary: hold}
