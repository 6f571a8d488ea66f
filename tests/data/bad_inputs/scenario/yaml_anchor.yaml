duration: 5
ik:
  gains: &pd {K: 400, D: 40}
