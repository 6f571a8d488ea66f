duration: 5
ik:
  torque_speed: {enabled: yes}
