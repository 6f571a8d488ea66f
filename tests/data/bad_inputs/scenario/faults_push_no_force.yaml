duration: 5
faults:
  push: [{hand: left, start: 1}]
