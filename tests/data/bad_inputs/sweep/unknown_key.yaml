# a sweep file's key that does not exist (tolerances: the axes are under axes:)
scenario: ../base.yaml
tolerances: [0.005, 0.01]
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
