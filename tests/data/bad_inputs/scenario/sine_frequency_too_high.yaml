duration: 5
trajectory: {type: sine, center: home, position_amplitude: 0.01, frequency: 50}
