duration: 5
expect:
  - {metric: qp.held_cycles, op: "==", value: 0}
