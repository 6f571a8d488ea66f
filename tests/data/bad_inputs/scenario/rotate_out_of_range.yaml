duration: 5
phases:
  - {name: a, primary: {type: hold, at: {from: home, rotate_deg: [0, 0, 270]}}}
