# an explicit list whose second entry sets a value of the wrong type
scenario: ../base.yaml
axes:
  - name: length
    list:
      - {label: short, duration: 0.05}
      - {label: odd, duration: 0.06, ik.bimanual: sometimes}
