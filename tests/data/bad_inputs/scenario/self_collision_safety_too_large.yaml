duration: 5
ik:
  self_collision: {enabled: true, safety_distance: 0.8}
