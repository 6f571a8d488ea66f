torso_yaw: 0
[torso_pitch, torso_roll]: 0
