# expect: bad_mode.yaml:4:9: key 'ik.mode': 'cosntrained' is not one of: task | constrained
duration: 5
ik:
  mode: cosntrained
