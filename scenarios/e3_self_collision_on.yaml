# E3 — self-collision, with the rows (docs/self_collision.md). Both hands, bimanual and in
# `constrained` mode (the relative-pose band (21)-(22) holds), are pulled back into the chest and then
# swept across it to the left, so that the right forearm crosses in front of the chest towards the
# left arm; then back home. The plant checks its self-contacts (the capsule proxies of the arms,
# torso, head and hands); the IK has the self-collision rows: the damper (5)-(6) on every pair closer
# than 0.06 m keeps it at least d_s = 0.02 m away, and the band gives way where they conflict.
# Claim: no plant self-contact, no reference sample closer than d_s, the plant within 1 mm of d_s,
# the reference inside the band at every sample.
name: e3_self_collision_on
description: hands pulled into the chest and swept across it, with the self-collision rows (nothing touches)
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
  self_collision: {enabled: true,  safety_distance: 0.02, influence_distance: 0.06, omega_n: 20, xi: 1}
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
  - self_collision.contact_cycles == 0
  - self_collision.min_distance.reference >= self_collision.safety_distance
  - self_collision.min_distance.plant >= self_collision.safety_distance + -0.001
  - samples_outside_band.reference == 0
  - qp.held_cycles == 0
