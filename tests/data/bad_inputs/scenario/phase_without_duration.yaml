duration: 5
phases:
  - {name: a, primary: hold}
  - {name: b, primary: hold}
