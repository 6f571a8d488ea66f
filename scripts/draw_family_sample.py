#!/usr/bin/env python3
"""Draw members of #20's E1 families at random and write them as a sweep file.

The families (docs/fidelity.md, "A sample of the families"): amplitudes up to 0.5 m, frequencies up
to 0.1 Hz with orientation amplitudes up to 25 deg, phases from {0, pi/8, pi/4, pi/2} per axis,
tolerances down to 3 mm / 0.5 deg, stabilizer omega from 30 to 150 rad/s, plant steps from 1 to
0.1 ms, sensor noise 1e-4 rad with one cycle of latency on about a third of the members. Each
member runs one whole period after the 3 s approach and is judged by E1's own expect: lines.

usage: draw_family_sample.py SEED COUNT > sweeps/e1_family_sample.yaml
The same SEED and COUNT give the same file (Python's random module, seeded); tests/cli/sample.sh
checks the shipped file against it.
"""
import random
import sys

PHASES = [0, 0.39269908, 0.78539816, 1.57079633]  # 0, pi/8, pi/4, pi/2
FIGURES = ["joint_limits.max_violation_plant", "qp.relaxed_cycles", "stabilizer.chatter",
           "stabilizer.saturated_cycles", "samples_outside_band.reference", "base.max_tilt"]


def members(seed, count):
    """The members as dicts of scenario keys (and 'label'), in the sweep's order."""
    rng = random.Random(seed)
    out = []
    for i in range(count):
        f = rng.choice([0.01, 0.03, 0.05, 0.1])
        m = {
            "label": "m%02d" % i,
            "trajectory.frequency": f,
            "trajectory.orientation_amplitude_deg": rng.choice([10, 15, 20, 25]),
            "duration": round(3 + 1 / f, 3),
            "trajectory.position_amplitude": rng.choice([0.2, 0.3, 0.35, 0.4, 0.45, 0.5]),
            "ik.tolerance.position": rng.choice([0.003, 0.005, 0.01, 0.015]),
            "ik.tolerance.orientation_deg": rng.choice([0.5, 1, 2]),
            "stabilizer.omega": rng.choice([30, 45, 60, 100, 150]),
            "control.substeps": rng.choice([1, 2, 4, 10]),
            "trajectory.phase": [rng.choice(PHASES) for _ in range(3)],
        }
        if rng.random() < 0.3:
            m["faults.noise.position"] = 1e-4
            m["faults.latency"] = 1
        out.append(m)
    return out


def value(v):
    if isinstance(v, list):
        return "[%s]" % ", ".join(value(x) for x in v)
    if isinstance(v, str):
        return '"%s"' % v
    return repr(v)  # floats as written above: 0.78539816, 0.0001


def sweep_text(seed, count):
    lines = [
        "# %d members of #20's E1 families drawn at random (seed %d), each judged by E1's own expect:" % (count, seed),
        "# lines: the reference inside the band, the plant within the band + 1 mm / 0.2 deg, no plant joint",
        "# more than 1 mrad past its limit, no held cycle. docs/fidelity.md (\"A sample of the families\") has",
        "# the result. Written by: scripts/draw_family_sample.py %d %d" % (seed, count),
        "#   duet sweep plan sweeps/e1_family_sample.yaml --out runs/sample",
        "#   duet sweep parallel runs/sample && duet sweep collect runs/sample",
        "name: e1_family_sample",
        "description: %d random members of the E1 families, one whole period each" % count,
        "scenario: ../scenarios/e1_tracking_constrained.yaml",
        "set:",
        "  log.every: 10",
        "axes:",
        "  - name: member",
        "    list:",
    ]
    for m in members(seed, count):
        lines.append("      - {" + ", ".join("%s: %s" % (k, value(v)) for k, v in m.items()) + "}")
    lines.append("figures:")
    lines += ["  - %s" % f for f in FIGURES]
    return "\n".join(lines) + "\n"


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    sys.stdout.write(sweep_text(int(sys.argv[1]), int(sys.argv[2])))


if __name__ == "__main__":
    main()
