# a sweep without axes
scenario: ../base.yaml
set: {duration: 0.1}
