# seeds: 0 is an empty axis
scenario: ../base.yaml
axes:
  - {name: seed, seeds: 0}
