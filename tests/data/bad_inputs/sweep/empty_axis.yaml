# an axis without values: the grid would have no runs
scenario: ../base.yaml
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
  - {name: tolerance, key: ik.tolerance.position, values: []}
