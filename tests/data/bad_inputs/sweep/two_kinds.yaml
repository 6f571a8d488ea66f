# an axis that is both a key with values and a seed axis
scenario: ../base.yaml
axes:
  - {name: method, key: ik.method, values: [constrained, weighted], seeds: 2}
