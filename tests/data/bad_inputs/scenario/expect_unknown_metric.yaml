duration: 5
expect:
  - relative_error.plant.max <= 0.02
