# expect: bimanual_not_bool.yaml:4:13: key 'ik.bimanual': expected true or false
duration: 5
ik:
  bimanual: yes please
