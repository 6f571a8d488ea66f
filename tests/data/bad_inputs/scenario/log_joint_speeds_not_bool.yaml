duration: 5
log: {every: 10, joint_speeds: sometimes}
