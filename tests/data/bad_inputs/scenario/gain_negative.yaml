duration: 5
ik:
  gains: {K: [400, 400, -400, 400, 400, 400]}
