duration: 5
faults:
  skip: 3
