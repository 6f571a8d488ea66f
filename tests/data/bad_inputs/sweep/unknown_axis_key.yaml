# an axis's key misspelt
scenario: ../base.yaml
axes:
  - name: tolerance
    key: ik.tolerance.position
    valeus: [0.005, 0.01]
