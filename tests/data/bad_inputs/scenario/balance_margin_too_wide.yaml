duration: 5
ik:
  balance: {enabled: true, margin: 0.2}
