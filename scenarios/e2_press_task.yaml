# E2 — three boxes pressed between the hands, lifted and moved (paper Section V-B), the
# baseline: the relative pose of the hands is only the 6-D task (27)-(29) about the spring target
# d*_spring = d* + f ⊘ k, no inequality band (SPEC §2). Same boxes, same k, same motion as
# e2_press_constrained.yaml: when the move asks past the reach, the hands' relative pose is not
# held (they shear ~5 cm along the palms), the boxes are dragged out of their place: a drop.
name: e2_press_task
description: three boxes pressed at 10 N, lifted and moved beyond the workspace (task)
seed: 1
duration: 16
model: {mjcf: models/e2_boxes.xml}
control: {dt: 0.001, substeps: 1}
object:
  type: boxes
  stiffness: 500        # N/m, k_object: the soft middle box's spring
  damping: 5            # N·s/m
  friction: 1.0
  mass: 0.1             # kg per box
  drop_distance: 0.03   # m across the pressing axis, in the right hand's frame
  force_window: 0.02    # s: the force is the mean over 20 ms (a force sensor's bandwidth)
ik:
  mode: task
  bimanual: false
  relative_target: home
  tolerance: {position: 0.001, orientation_deg: 0.5}
  damper: {omega_n: 20, xi: 1}
  gains:
    K: [100, 100, 100, 100, 100, 100]
    D: [20, 20, 20, 20, 20, 20]
  # posture 1e-3, the default: at 1e-4 the arms drifted to their joint limits at the far reach, and
  # the press at stabilizer.omega = 30 lost its boxes on the way back (docs/fidelity.md)
  weights: {task: [1, 1, 1, 0.1, 0.1, 0.1], smoothing: 1.0e-4, posture: 1.0e-3}
  spring:
    force: [0, 0, -10, 0, 0, 0]              # N: −z pushes (pressing)
    stiffness: [417, 417, 417, 100, 100, 100]   # N/m: k = k_eff, calibrated (500·8.35/10)
    ramp: 0.5                                   # s: f engaged along a min-jerk blend (d*_spring moves f/k)
stabilizer: {omega: 100}
phases:
  - name: approach                 # each hand 6.25 mm inward: the palms just touch the row
    duration: 2
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.00625, 0]}, duration: 1.5}
    secondary: {type: min_jerk, to: {from: home, offset: [0, -0.00625, 0]}, duration: 1.5}
  - name: press                    # the spring target squeezes the row by f/k
    duration: 2
    bimanual: true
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
  - name: back                     # 3 cm above the stand (the boxes may have slipped down)
    duration: 4
    measure: true
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.00625, 0.03]}, duration: 3}
  - name: release                  # the hands open 2 cm each: the boxes drop onto the stand
    bimanual: false
    grasp: false
    mode: task
    primary: {type: min_jerk, to: {from: phase_start, offset: [0, -0.02, 0]}, duration: 1}
    secondary: {type: min_jerk, to: {from: phase_start, offset: [0, 0.02, 0]}, duration: 1}
expect:
  # the claim: a box leaves its place between the hands (at t ≈ 8.4 s for f = 5, 10 and 15 N)
  - object.dropped == 1
