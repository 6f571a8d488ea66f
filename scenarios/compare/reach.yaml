# Reach: the primary hand is sent 0.45 m forward and 0.10 m out, beyond what the arms reach, so
# both arms stretch towards their straight (singular) configuration; the left hand follows through
# T (27). Claim of the proposed method: the reference relative pose never leaves its band while the
# command is out of reach.
name: reach
description: a reach 0.45 m forward, past the workspace's edge, and back
seed: 1
duration: 12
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
phases:
  - name: reach
    duration: 4
    primary: {type: min_jerk, to: {from: home, offset: [0.45, -0.10, 0.05]}, duration: 4}
  - name: hold
    duration: 4
    primary: {type: hold, at: phase_start}
  - name: back
    primary: {type: min_jerk, to: home, duration: 4}
expect:   # the proposed method's claim (ik.method: constrained)
  - samples_outside_band.reference == 0
  - relative_error.reference.max_abs <= tolerance
  - qp.held_cycles == 0
  - joint_limits.max_violation_reference <= 1e-12   # on the limit, up to the integration's rounding
