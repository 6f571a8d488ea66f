# E2 — calibration of the spring stiffness k for the three boxes (docs/e2.md). The hands press the
# row at rest on its stand with k = k_object = 500 N/m (the soft middle box's spring), as if the
# hands were rigid; the measured pressing force F is less than f because the hands yield under the
# load (stabilizer compliance): F = k_eff·f/k. Read k_eff = k·F/f from summary.json
# (object.force.measured.median) and use it as ik.spring.stiffness in e2_press_*.yaml.
name: e2_calibrate_press
description: calibration of k, three boxes pressed at f = 10 N with k = k_object, no motion
seed: 1
duration: 6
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
  mode: constrained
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
    force: [0, 0, -10, 0, 0, 0]                 # N: −z pushes (pressing)
    stiffness: [500, 500, 500, 100, 100, 100]   # N/m: k = k_object (rigid hands assumed)
stabilizer: {omega: 100}
phases:
  - name: approach                 # each hand 6.25 mm inward: the palms just touch the row
    duration: 2
    mode: task                     # the band about d*_spring would hold the hands apart
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.00625, 0]}, duration: 1.5}
    secondary: {type: min_jerk, to: {from: home, offset: [0, -0.00625, 0]}, duration: 1.5}
  - name: press                    # the spring target squeezes the row by f/k
    duration: 2
    bimanual: true
    mode: constrained
    capture_relative_target: true
    grasp: true
    primary: {type: hold, at: phase_start}
  - name: hold
    measure: true
    primary: {type: hold, at: phase_start}
expect:
  # F/f = k_eff/k_object: the servo compliance of the two arms in series with the soft box
  # (1/k_eff = 1/k_servo + 1/k_object); k_eff = 500·(1 + relative_error.median) N/m
  - object.force.relative_error.median <= -0.05
  - object.force.relative_error.median >= -0.25
  - object.dropped == 0
