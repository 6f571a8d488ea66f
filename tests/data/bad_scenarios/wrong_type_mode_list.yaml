# expect: wrong_type_mode_list.yaml:4:9: key 'ik.mode': expected a string
duration: 5
ik:
  mode: [task]
