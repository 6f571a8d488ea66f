duration: 5
trajectory: {type: replay}
