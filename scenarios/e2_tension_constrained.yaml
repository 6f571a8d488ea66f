# E2 — paper strip held between the hands under a commanded tension (paper Section V-B), the
# proposed method: the relative pose of the hands is a 6-D inequality band about the spring target
# d*_spring = d* + f ⊘ k (SPEC §2), so the strip keeps its stretch while the hands lift and move it.
#
# f along +z of the right hand frame (its z axis points at the left hand) pulls: tension. The strip
# is a one-sided tendon spring (k_object = object.stiffness) from the right palm to the left hand;
# the spring stiffness k of the IK is the calibrated effective stiffness of hands + strip in series
# (docs/e2.md, scenarios/e2_calibrate_tension.yaml), so that the measured tension is ≈ f.
# The move asks the right hand 0.35 m forward and 0.25 m up: past the reach of the arms.
name: e2_tension_constrained
description: paper strip at 5 N through lift and move beyond the workspace (constrained)
seed: 1
duration: 16
model: {mjcf: models/e2_strip.xml}
control: {dt: 0.001, substeps: 1}
object:
  type: strip
  stiffness: 300        # N/m, k_object
  damping: 1            # N·s/m
  tear_force: 9.5       # N (constrained peaks at 8.3 N for f = 8 N)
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
    stiffness: [261, 261, 261, 100, 100, 100]   # N/m: k = k_eff, calibrated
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
  - name: lift_and_move            # beyond the reach at its end
    duration: 4
    measure: true
    primary: {type: min_jerk, to: {from: phase_start, offset: [0.42, 0, 0.3]}, duration: 3}
  - name: back
    duration: 4
    measure: true
    primary: {type: min_jerk, to: {from: home, offset: [0, 0.01, 0]}, duration: 3}
  - name: release
    bimanual: false
    grasp: false
    primary: {type: hold, at: phase_start}
expect:
  - object.torn == 0
  - object.slack_cycles == 0
  - object.force.relative_error.max <= 0.25
  - object.force.relative_error.min >= -0.25
  - qp.held_cycles == 0
  # the band: the reference keeps the relative pose within ±Δd of d*_spring, also while f ramps in
  - samples_outside_band.reference == 0
