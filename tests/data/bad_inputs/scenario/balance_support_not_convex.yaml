duration: 5
ik:
  balance:
    enabled: true
    support: [0.22, 0, -0.22, 0, 0, 0.275, 0, -0.275]
