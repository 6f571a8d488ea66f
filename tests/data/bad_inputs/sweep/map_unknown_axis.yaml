# the map names an axis the sweep does not have
scenario: ../base.yaml
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
  - {name: seed, seeds: 2}
map: {x: frequency, y: method}
