duration: 3
phases:
  - {name: approach, duration: 3, primary: hold}
  - {name: track, primary: hold}
