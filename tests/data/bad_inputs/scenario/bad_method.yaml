duration: 5
ik:
  method: pseudoinverse
