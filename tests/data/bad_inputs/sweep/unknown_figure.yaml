# a figure summary.json does not have
scenario: ../base.yaml
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
figures: [relative_error.plant.rms]
