duration: 5
trajectory: {type: sine, center: home, amplitude: 0.01}
