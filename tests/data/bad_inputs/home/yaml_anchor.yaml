torso_yaw: &zero 0
torso_pitch: *zero
