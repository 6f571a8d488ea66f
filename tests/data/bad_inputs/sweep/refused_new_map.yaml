# a key of a section the base scenario does not have: the scenario's check names its parent
scenario: ../base.yaml
axes:
  - {name: frequency, key: trajectory.frequency, values: [0.01, 0.02]}
