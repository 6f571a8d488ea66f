wheel_left: 0
wheel_right: '0
