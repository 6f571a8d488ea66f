duration: 5
trajectory: {type: circle}
