torso_yaw: 0
torso_pitch: [0
