# the base scenario file does not exist
scenario: ../no_such_scenario.yaml
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
