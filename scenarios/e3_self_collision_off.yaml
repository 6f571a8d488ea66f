# E3 — self-collision, without the rows (docs/self_collision.md). Both hands, bimanual and in
# `constrained` mode (the relative-pose band (21)-(22) holds), are pulled back into the chest and then
# swept across it to the left, so that the right forearm crosses in front of the chest towards the
# left arm; then back home. The plant checks its self-contacts (the capsule proxies of the arms,
# torso, head and hands); the IK has no self-collision rows, so its reference goes through the chest.
# Claim: the reference's proxies overlap (negative distance) and the plant's arms touch its chest.
name: e3_self_collision_off
description: hands pulled into the chest and swept across it, no self-collision rows (the plant touches)
seed: 1
duration: 12
control: {dt: 0.001, substeps: 1}
plant: {self_contacts: true}
report: {self_collision: true}
ik:
  mode: constrained
  bimanual: true
  relative_target: home
  tolerance: {position: 0.015, orientation_deg: 2}   # Table II
  damper: {omega_n: 20, xi: 1}
  gains:
    K: [400, 400, 400, 400, 400, 400]
    D: [40, 40, 40, 40, 40, 40]
  weights: {task: [1, 1, 1, 0.1, 0.1, 0.1], smoothing: 1.0e-4, posture: 1.0e-4}
  self_collision: {enabled: false, safety_distance: 0.02, influence_distance: 0.06, omega_n: 20, xi: 1}
stabilizer: {omega: 100}
phases:
  - name: pull_in                  # both hands 0.42 m back, into the chest
    duration: 3
    primary: {type: min_jerk, to: {from: home, offset: [-0.42, 0, -0.05]}}
  - name: sweep_left               # across the chest, the right forearm towards the left arm
    duration: 3
    primary: {type: min_jerk, to: {from: phase_start, offset: [0.05, 0.25, 0]}}
  - name: return
    duration: 4
    primary: {type: min_jerk, to: home}
  - name: rest
    primary: hold
expect:
  - self_collision.min_distance.reference < 0
  - self_collision.contact_cycles >= 100
  - samples_outside_band.reference == 0
