# an explicit list without entries
scenario: ../base.yaml
axes:
  - name: speed
    list: []
