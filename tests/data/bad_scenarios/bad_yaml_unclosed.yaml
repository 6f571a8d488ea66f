# expect: bad_yaml_unclosed.yaml:4:1: bad YAML: end of map flow not found
duration: 5
ik: {mode: task
