# A valid scenario: the base of the corpus cases that give their bad input through --set.
name: bad_input_base
duration: 0.05
ik: {mode: constrained}
phases:
  - {name: approach, duration: 0.02, primary: hold}
  - {name: hold, primary: hold}
