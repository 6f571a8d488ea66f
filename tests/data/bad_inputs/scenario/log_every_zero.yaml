duration: 5
log: {every: 0}
