duration: 5
faults:
  nonfinite: {start: 1, cycles: 10, value: zero}
