# the same scenario key in set: and on an axis: which would win?
scenario: ../base.yaml
set: {ik.method: constrained}
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
