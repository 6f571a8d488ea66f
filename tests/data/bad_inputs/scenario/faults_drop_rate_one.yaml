duration: 5
faults: {drop_rate: 1.0}
