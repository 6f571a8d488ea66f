# expect: unknown_generator.yaml:3:20: key 'trajectory.type': 'circle' is not one of
duration: 5
trajectory: {type: circle}
