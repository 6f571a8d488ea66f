# a misspelt scenario key in the overrides of every run
scenario: ../base.yaml
set:
  ik.tolerence.position: 0.01
axes:
  - {name: method, key: ik.method, values: [constrained, weighted]}
