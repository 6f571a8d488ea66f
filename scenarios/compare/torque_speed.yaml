# T-N: a fast vertical sine of both hands (0.15 m at 1.2 Hz, 8.5 m/s² peak) with 1.5 kg in each
# hand at the plant (the controller keeps its nominal model): the torques reach the T-N curve.
# Claim of the proposed method: the reference relative pose never leaves its band although the
# torque limits bind.
name: torque_speed
description: fast heavy vertical sine, the T-N curve binding
seed: 1
duration: 8
control:
  dt: 0.001
  substeps: 1
ik:
  method: constrained  # duet compare replaces it by each method
  bimanual: true
  relative_target: home
  tolerance: {position: 0.015, orientation_deg: 2}   # Table II
  damper: {omega_n: 20, xi: 1}                       # Table II
  gains: {K: [400, 400, 400, 400, 400, 400], D: [40, 40, 40, 40, 40, 40]}
  weights: {task: [1, 1, 1, 0.1, 0.1, 0.1], smoothing: 1.0e-4, posture: 1.0e-4}
stabilizer:
  omega: 100
trajectory:
  type: sine
  center: home
  position_amplitude: [0.05, 0.05, 0.15]
  orientation_amplitude_deg: 5
  frequency: 1.2
  phase: [0, 0.392699081698724, 0]
phases:
  - name: approach
    duration: 2
    primary: {type: min_jerk, to: trajectory_start}
  - name: shake
    primary: trajectory
faults:
  model_error: {payload: {right: 1.5, left: 1.5}}
expect:   # the proposed method's claim (ik.method: constrained)
  - samples_outside_band.reference == 0
  - relative_error.reference.max_abs <= tolerance
  - qp.held_cycles == 0
  - joint_limits.max_violation_reference <= 1e-12   # on the limit, up to the integration's rounding
