# Joint limits: the primary hand pitches its palm by 90°, then draws back and up towards the
# shoulder, which drives a wrist and an elbow into their limits (r_wrist_pitch ±1.2 rad,
# r_elbow_pitch [0, 2.5] rad; home −0.39 and 1.42) while the left hand follows through T (27).
# Claim of the proposed method: the reference relative pose never leaves its band, the joint limits
# hold at the reference.
name: joint_limits
description: palm pitched 90 deg, then drawn back; wrist pitch and elbow at their limits
seed: 1
duration: 16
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
  - name: pitch                    # the palm pitched 90°: the wrist pitch at its limit
    duration: 3
    primary: {type: min_jerk, to: {from: home, rotate_deg: [0, 90, 0]}, duration: 3}
  - name: hold_pitch
    duration: 2
    primary: {type: hold, at: phase_start}
  - name: unpitch
    duration: 3
    primary: {type: min_jerk, to: home, duration: 3}
  - name: draw_back                # the hand drawn back and up towards the shoulder: the elbow at its limit
    duration: 3
    primary: {type: min_jerk, to: {from: home, offset: [-0.20, 0, 0.15]}, duration: 3}
  - name: hold_back
    duration: 2
    primary: {type: hold, at: phase_start}
  - name: return
    primary: {type: min_jerk, to: home, duration: 3}
expect:   # the proposed method's claim (ik.method: constrained)
  - samples_outside_band.reference == 0
  - relative_error.reference.max_abs <= tolerance
  - qp.held_cycles == 0
  - joint_limits.max_violation_reference <= 1e-12   # on the limit, up to the integration's rounding
