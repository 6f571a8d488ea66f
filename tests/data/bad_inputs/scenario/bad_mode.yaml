duration: 5
ik:
  mode: cosntrained
