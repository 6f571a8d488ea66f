duration: 5
phases:
  - {name: a, primary: {type: hold, at: {from: nowhere}}}
