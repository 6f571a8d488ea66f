# A SHORT sweep for the backend tests (tests/cli/sweep_*.sh): 24 runs of 3 s each (a 0.5 s approach,
# 2.5 s of the sine; about 0.3 s of wall time each) — the tests compare what the backends produce (the same log.csv run by run, a resume that
# reruns only the missing runs), not the claim of E1, which needs its 103 s (sweeps/e1_guarantee_map.yaml).
# Sensor noise makes the seed matter: each seed's log is its own.
name: short_24
description: 3 s of E1 (short, for the backend tests) over 3 tolerances x 2 methods x 4 seeds
scenario: ../../../scenarios/e1_tracking_constrained.yaml
set:
  duration: 3
  phases.0.duration: 0.5
  log.every: 10
  faults.noise.position: 1.0e-4
axes:
  - name: tolerance
    list:
      - {ik.tolerance.position: 0.005, ik.tolerance.orientation_deg: 1}
      - {ik.tolerance.position: 0.01, ik.tolerance.orientation_deg: 1.5}
      - {ik.tolerance.position: 0.015, ik.tolerance.orientation_deg: 2}
  - name: method
    key: ik.method
    values: [constrained, weighted]
  - name: seed
    seeds: 4
figures: [tracking.primary_rms_position, qp.relaxed_cycles]
map: {x: method, y: tolerance}
