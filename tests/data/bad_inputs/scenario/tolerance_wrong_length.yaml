duration: 5
ik:
  tolerance:
    position: [0.01, 0.02]
