duration: 5
faults:
  weak_actuator: {joints: [r_knee], scale: 0.5}
