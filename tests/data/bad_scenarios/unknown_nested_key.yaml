# expect: unknown_nested_key.yaml:4:3: key 'ik.tolerence': unknown key
duration: 5
ik:
  tolerence: {position: 0.01}
