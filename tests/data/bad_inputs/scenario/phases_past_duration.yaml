duration: 5
phases:
  - {name: a, duration: 6, primary: hold}
  - {name: b, primary: hold}
