duration: 5
faults:
  latency: -1
