duration: 5
ik:
  tolerence: {position: 0.01}
