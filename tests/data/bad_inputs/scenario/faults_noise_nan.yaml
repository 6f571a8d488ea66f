duration: 5
faults:
  noise: {position: {arm: .nan}}
