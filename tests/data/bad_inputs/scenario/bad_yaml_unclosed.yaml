duration: 5
ik: {mode: task
