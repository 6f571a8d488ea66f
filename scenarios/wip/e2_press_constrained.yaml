# E2 — three boxes pressed between the hands, lifted and moved (paper Section V-B), the proposed
# method: the relative pose of the hands is a 6-D inequality band about the spring target
# d*_spring = d* + f ⊘ k (SPEC §2); friction from the palms holds the boxes.
#
# f along −z of the right hand frame (its z axis points at the left hand) pushes: pressing. The
# force is measured from MuJoCo's contacts between the hands and the boxes (mj_contactForce); the
# spring stiffness k of the IK is the calibrated effective stiffness of hands, contacts and boxes in
# series (docs/e2.md, scenarios/e2_calibrate_press.yaml).
# The move asks the right hand 0.35 m forward and 0.25 m up: past the reach of the arms.
name: e2_press_constrained
description: three boxes pressed at 10 N, lifted and moved beyond the workspace (constrained)
seed: 1
duration: 16
model: {mjcf: models/e2_boxes.xml}
control: {dt: 0.001, substeps: 1}
object:
  type: boxes
  friction: 1.0
  mass: 0.1             # kg per box
  drop_distance: 0.03   # m from its place in the right hand's frame
ik:
  mode: constrained
  bimanual: false
  relative_target: home
  tolerance: {position: 0.001, orientation_deg: 0.5}
  damper: {omega_n: 20, xi: 1}
  gains:
    K: [100, 100, 100, 100, 100, 100]
    D: [20, 20, 20, 20, 20, 20]
  weights: {task: [1, 1, 1, 0.1, 0.1, 0.1], smoothing: 1.0e-4, posture: 1.0e-4}
  spring:
    force: [0, 0, -10, 0, 0, 0]              # N: −z pushes (pressing)
    stiffness: [486, 486, 486, 100, 100, 100]   # N/m: k = k_eff, calibrated
stabilizer: {omega: 100}
phases:
  - name: approach                 # each hand 5.25 mm inward: touching the row of boxes
    duration: 2
    mode: task                     # the band about d*_spring would hold the hands apart
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.00525, 0]}, duration: 1.5}
    secondary: {type: min_jerk, to: {from: home, offset: [0, -0.00525, 0]}, duration: 1.5}
  - name: press                    # the spring target pushes by f/k
    duration: 2
    bimanual: true
    mode: constrained
    capture_relative_target: true
    grasp: true
    primary: {type: hold, at: phase_start}
  - name: hold
    duration: 2
    measure: true
    primary: {type: hold, at: phase_start}
  - name: lift_and_move            # beyond the reach at its end
    duration: 4
    measure: true
    primary: {type: min_jerk, to: {from: phase_start, offset: [0.42, 0, 0.3]}, duration: 3}
  - name: back                     # 1 cm above the stand
    duration: 4
    measure: true
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.00525, 0.01]}, duration: 3}
  - name: release
    bimanual: false
    grasp: false
    primary: {type: hold, at: phase_start}
expect:
  - object.dropped == 0
  - object.force.relative_error.max <= 0.25
  - object.force.relative_error.min >= -0.25
  - qp.held_cycles == 0
