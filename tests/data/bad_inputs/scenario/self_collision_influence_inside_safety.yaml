duration: 5
ik:
  self_collision: {enabled: true, safety_distance: 0.05, influence_distance: 0.04}
