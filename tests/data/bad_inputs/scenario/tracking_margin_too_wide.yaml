duration: 5
stabilizer: {omega: 30}
ik:
  tolerance: {position: 0.003, orientation_deg: 0.5}
  tracking_margin: [0, 0, 0, 0.2, 0.2, 0.2]
