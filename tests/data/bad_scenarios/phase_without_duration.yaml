# expect: phase_without_duration.yaml:4:5: key 'phases.0': every phase but the last needs a 'duration'
duration: 5
phases:
  - {name: a, primary: hold}
  - {name: b, primary: hold}
