duration: 5
trajectory: {type: sine, center: middle}
