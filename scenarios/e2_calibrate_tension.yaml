# E2 — calibration of the spring stiffness k for the strip (docs/e2.md). The hands hold the strip
# still with k = k_object = 300 N/m, as if the hands were rigid; the measured tension F is less than
# f because the hands yield under the load (stabilizer compliance): F = k_eff·f/k. Read
# k_eff = k·F/f from summary.json (object.force.measured.median) and use it as ik.spring.stiffness.
name: e2_calibrate_tension
description: calibration of k, strip held still at f = 5 N with k = k_object
seed: 1
duration: 7
model: {mjcf: models/e2_strip.xml}
control: {dt: 0.001, substeps: 1}
object:
  type: strip
  stiffness: 300        # N/m, k_object
  damping: 1            # N·s/m
  tear_force: 12        # N
  slack_force: 1        # N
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
    force: [0, 0, 5, 0, 0, 0]            # N: +z pulls (tension)
    stiffness: [300, 300, 300, 100, 100, 100]   # N/m: k = k_object (rigid hands assumed)
    ramp: 0.5                                   # s: f engaged along a min-jerk blend (d*_spring moves f/k)
stabilizer: {omega: 100}
phases:
  - name: approach                 # each hand 1 cm toward the other, bimanual off
    duration: 2
    mode: task                     # the band about d*_spring would hold the hands apart
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.01, 0]}, duration: 1.5}
    secondary: {type: min_jerk, to: {from: home, offset: [0, -0.01, 0]}, duration: 1.5}
  - name: grasp                    # hold the ends; the spring target stretches the strip by f/k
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
expect:
  # F/f = k_eff/k_object: the servo compliance of the two arms in series with the strip
  # (1/k_eff = 1/k_servo + 1/k_object); k_eff = 300·(1 + relative_error.median) N/m
  - object.force.relative_error.median <= -0.05
  - object.force.relative_error.median >= -0.20
  - object.torn == 0
