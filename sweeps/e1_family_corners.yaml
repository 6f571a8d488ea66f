# The corners of #20's E1 families on the fast sine (0.1 Hz, 25°, 13 s: the 3 s approach and one
# whole period), each judged by E1's own expect: lines (scenarios/e1_tracking_constrained.yaml): the
# reference inside the band, the plant within the band + 1 mm / 0.2°, no plant joint more than 1 mrad
# past its limit, no held cycle. Amplitudes 0.35 / 0.5 m, tolerances 3 mm / 0.5° and 15 mm / 2°,
# the stabilizer at ω = 30 and 150, three phases, plant steps 1 and 0.1 ms, without and with the
# balance rows (ik.balance): 96 runs. docs/fidelity.md ("The family's corners") has the result.
#   duet sweep plan sweeps/e1_family_corners.yaml --out runs/corners
#   duet sweep parallel runs/corners && duet sweep collect runs/corners
name: e1_family_corners
description: E1 on the 0.1 Hz / 25° sine over amplitude, tolerance, stabilizer omega, phase, plant step and the balance rows
scenario: ../scenarios/e1_tracking_constrained.yaml
set:
  log.every: 10
  trajectory.frequency: 0.1
  trajectory.orientation_amplitude_deg: 25
  duration: 13
axes:
  - name: balance
    key: ik.balance.enabled
    values: [false, true]
  - name: amplitude_m
    key: trajectory.position_amplitude
    values: [0.35, 0.5]
  - name: tolerance
    list:
      - {label: 3 mm / 0.5°, ik.tolerance.position: 0.003, ik.tolerance.orientation_deg: 0.5}
      - {label: 15 mm / 2°, ik.tolerance.position: 0.015, ik.tolerance.orientation_deg: 2}
  - name: omega
    key: stabilizer.omega
    values: [30, 150]
  - name: phase
    list:
      - {label: "0 0 0", trajectory.phase: [0, 0, 0]}
      - {label: "π/4 π/8 π/2", trajectory.phase: [0.78539816, 0.39269908, 1.57079633]}
      - {label: "π/2 π/2 π/2", trajectory.phase: [1.57079633, 1.57079633, 1.57079633]}
  - name: substeps
    key: control.substeps
    values: [1, 10]
figures:
  - joint_limits.max_violation_plant
  - qp.relaxed_cycles
  - stabilizer.chatter
  - base.max_tilt
