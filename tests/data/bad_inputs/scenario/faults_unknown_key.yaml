duration: 5
faults:
  lag: 2
