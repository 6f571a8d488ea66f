# expect: bad_yaml_indent.yaml:5:2: bad YAML: end of map not found
duration: 5
ik:
  mode: task
 bimanual: true
