# expect: bad_pose_ref.yaml:3:34: key 'trajectory.center': 'middle' is not one of: home | phase_start | trajectory_start
duration: 5
trajectory: {type: sine, center: middle}
