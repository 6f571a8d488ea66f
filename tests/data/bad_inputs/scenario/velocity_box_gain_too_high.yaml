duration: 5
control: {dt: 0.01}
ik:
  velocity_box: {gain: 500}
