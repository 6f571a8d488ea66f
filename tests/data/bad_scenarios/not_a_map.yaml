# expect: not_a_map.yaml: a scenario file must be a YAML map
- duration: 5
