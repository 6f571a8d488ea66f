duration: 5
ik:
  relative_target: {position: [0, 3.5, 0]}
