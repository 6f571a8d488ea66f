seed: -3
duration: 5
