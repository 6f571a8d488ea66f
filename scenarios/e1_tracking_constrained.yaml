# E1 — relative pose on a predefined trajectory (paper Section V-A, Fig. 4-5), the proposed method:
# the relative pose of the hands is a 6-D inequality constraint of the QP (21)-(22).
#
# The right (primary) hand follows the Table I sine about its home pose; the left hand follows it
# through the fixed relative transform T (27). The command leaves the reachable workspace on purpose.
# Claim: the reference relative pose stays within ±0.015 m and ±2° at every control sample; the
# plant within that band plus 1 mm / 0.2° (the stabilizer's tracking error), no joint of the plant
# more than 1 mrad past its limit.
name: e1_tracking_constrained
description: Table I sine on the right hand, bimanual inequality constraint on (constrained)
seed: 1
duration: 103          # s: 3 s approach + the 100 s sine (one period at 0.01 Hz)
control:
  dt: 0.001            # s, 1 kHz controller
  substeps: 1          # plant timestep = dt / substeps
ik:
  mode: constrained
  bimanual: true
  relative_target: home            # d*: the relative pose of the hands at the home posture
  tolerance:                       # Table II
    position: 0.015                # m, Δd_p on x, y, z
    orientation_deg: 2             # Δd_o on x, y, z
  damper: {omega_n: 20, xi: 1}     # Table II: the band's (5)-(6), (21)-(22)
  # duet's: |q̈| ≤ 30 rad/s², far above what the sine needs (it never binds at 0.01 Hz); at 0.1 Hz
  # it stops the reference's 100-415 rad/s² swings at the band's edge, which the plant cannot follow
  # (docs/fidelity.md, "The acceleration cap"). The joint limits' damper (32)-(33), which Table II
  # does not give, at 10 rad/s: at 20 the torso, braked against its limits within its T-N curve,
  # met the band in infeasible cycles (docs/fidelity.md, "A sample of the families")
  joint_limits: {qdd_max: 30, omega_n: 10}
  # not published; ours (docs/controller.md): critically damped PD of the task (26), ω = 20 rad/s
  gains:
    K: [400, 400, 400, 400, 400, 400]
    D: [40, 40, 40, 40, 40, 40]
  weights:
    task: [1, 1, 1, 0.1, 0.1, 0.1]   # W1 per hand: position, orientation
    smoothing: 1.0e-4                # W2 (30)
    # null-space posture towards home (duet's addition), 1e-3: at 1e-4 the arms drifted on the 0.45 m
    # sine until seven joints sat at their limits and the band became infeasible (docs/fidelity.md,
    # "A sample of the families")
    posture: 1.0e-3
stabilizer:
  omega: 100                       # rad/s: Kp = ω², Kd = 2ω (ω·dt = 0.1), arms and wrists
  omega_torso: 60                  # rad/s: the torso carries the upper body on the wheeled base
trajectory:                        # Table I
  type: sine
  center: home
  position_amplitude: 0.35         # m
  orientation_amplitude_deg: 10
  frequency: 0.01                  # Hz
  # Table I gives the phase as "0–π/4": our reading spreads it over the axes x, y, z
  phase: [0, 0.392699081698724, 0.785398163397448]
phases:
  - name: approach                 # minimum-jerk move from home to the sine's first pose
    duration: 3
    primary: {type: min_jerk, to: trajectory_start}
  - name: track
    primary: trajectory
expect:
  - samples_outside_band.reference == 0
  - relative_error.reference.max_abs <= tolerance
  - relative_error.plant.max_abs <= tolerance + [0.001, 0.001, 0.001, 0.2, 0.2, 0.2]
  - qp.held_cycles == 0
  - joint_limits.max_violation_reference <= 0
  - joint_limits.max_violation_plant <= 0.001
