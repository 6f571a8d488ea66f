duration: 5
ik:
  tolerance: {position: 0.01}
  band_margin: [0.008, 0, 0, 0, 0, 0]
