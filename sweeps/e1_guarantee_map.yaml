# Where E1's designed bound holds: the relative pose of the hands against its band (the tolerance
# Δd of (21)-(22)) over the band's width, the speed of the Table I sine and its amplitude, for the
# proposed method (constrained: the band is a constraint of the QP) and the paper's "task" case
# (weighted: no bimanual rows). Every run in full: the 3 s approach and one whole period of the sine
# (103 s at 0.01 Hz, Table I; 53 s at 0.02 Hz; 23 s at 0.05 Hz; 13 s at 0.1 Hz).
# Each run is judged by E1's own expect: lines (scenarios/e1_tracking_constrained.yaml): the
# reference inside the band at every sample, the plant within the band + 1 mm / 0.2°, no plant joint
# more than 1 mrad past its limit. docs/sweeps.md shows the map.
#   duet sweep plan sweeps/e1_guarantee_map.yaml --out runs/e1_map
#   duet sweep parallel runs/e1_map && duet sweep collect runs/e1_map
name: e1_guarantee_map
description: E1 over tolerance x frequency x amplitude, constrained and weighted (task)
scenario: ../scenarios/e1_tracking_constrained.yaml
set:
  log.every: 10
axes:
  - name: method
    key: ik.method
    values: [constrained, weighted]
  - name: amplitude_m
    key: trajectory.position_amplitude
    values: [0.35, 0.5]
  - name: tolerance
    list:
      - {label: 3 mm / 0.5°, ik.tolerance.position: 0.003, ik.tolerance.orientation_deg: 0.5}
      - {label: 5 mm / 1°, ik.tolerance.position: 0.005, ik.tolerance.orientation_deg: 1}
      - {label: 15 mm / 2°, ik.tolerance.position: 0.015, ik.tolerance.orientation_deg: 2}
  - name: frequency_hz
    list:
      - {label: "0.01", trajectory.frequency: 0.01, duration: 103}
      - {label: "0.02", trajectory.frequency: 0.02, duration: 53}
      - {label: "0.05", trajectory.frequency: 0.05, duration: 23}
      - {label: "0.1", trajectory.frequency: 0.1, duration: 13}
figures:                           # besides the default columns (verdict, worst max|error|/tolerance, samples outside the band)
  - joint_limits.max_violation_plant
  - qp.relaxed_cycles
  - qp.held_cycles
  - tracking.primary_rms_position
map: {x: frequency_hz, y: tolerance}
