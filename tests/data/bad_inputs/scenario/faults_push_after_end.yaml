duration: 5
faults:
  push: {hand: right, force: [0, 20, 0], start: 8, duration: 0.2}
