# the second value is out of the key's range: the scenario refuses it
scenario: ../base.yaml
axes:
  - name: tolerance
    key: ik.tolerance.position
    values: [0.005, -0.01]
