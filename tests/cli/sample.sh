#!/usr/bin/env bash
# A sample of the families (docs/fidelity.md, "A sample of the families"): sweeps/e1_family_sample.yaml
# (checked to be what scripts/draw_family_sample.py 7 40 writes) in full, 40 runs through GNU
# parallel, and its table rebuilt from the collected sweep.csv and compared with the table in
# docs/fidelity.md: the pass count, the members that fail and the lines they fail, the reference's
# samples outside the band and the relaxed cycles exactly, the worst plant max / tolerance within
# 0.01 and the joint overrun within 0.02 mrad. The new table is printed; a mismatch names the member
# and the column.
# usage: sample.sh DUET SOURCE_DIR OUT_DIR
set -euo pipefail
duet=$1 src=$2 out=$3
# shellcheck source=tests/cli/sweep_in_full.sh
source "$src/tests/cli/sweep_in_full.sh"
require_parallel
/usr/bin/python3 "$src/scripts/draw_family_sample.py" 7 40 | diff - "$src/sweeps/e1_family_sample.yaml" ||
  { echo "FAIL: sweeps/e1_family_sample.yaml is not what scripts/draw_family_sample.py 7 40 writes"; exit 1; }
sweep_in_full "$duet" "$src/sweeps/e1_family_sample.yaml" "$out"
/usr/bin/python3 - "$out" "$src" <<'PY'
import csv, importlib.util, json, sys
out, src = sys.argv[1], sys.argv[2]
spec = importlib.util.spec_from_file_location("draw", src + "/scripts/draw_family_sample.py")
draw = importlib.util.module_from_spec(spec)
spec.loader.exec_module(draw)
members = {m["label"]: m for m in draw.members(7, 40)}
runs = list(csv.DictReader(open(out + "/sweep.csv")))
if len(runs) != 40 or any(r["state"] != "complete" for r in runs):
    sys.exit("sample.sh: %d runs, %d not complete" % (len(runs), sum(r["state"] != "complete" for r in runs)))
SHORT = {"samples_outside_band.reference == 0": "reference out",
         "relative_error.reference.max_abs <= tolerance": "reference max",
         "qp.held_cycles == 0": "held",
         "joint_limits.max_violation_reference <= 0": "reference joint",
         "joint_limits.max_violation_plant <= 0.001": "plant joint"}
PHASE = {0: "0", 0.39269908: "π/8", 0.78539816: "π/4", 1.57079633: "π/2"}
header = ("| member | amplitude (m) | f (Hz), orientation amplitude (°) | tolerance | ω (rad/s) | h (ms) "
          "| phase | noise | fails | worst plant max / tolerance | reference samples outside | relaxed cycles "
          "| joint overrun (mrad) | base lean (rad) |")
rows, passed = {}, 0
for r in runs:
    if r["expect_pass"] == "true":
        passed += 1
        continue
    m = members[r["member"]]
    summary = json.load(open("%s/%s/summary.json" % (out, r["out"])))
    fails = [v["expect"] for v in summary["verdict"] if not v["pass"]]
    short = ", ".join(SHORT.get(f, "plant max" if f.startswith("relative_error.plant") else f) for f in fails)
    rows[r["member"]] = [
        "%g" % m["trajectory.position_amplitude"],
        "%g, %g" % (m["trajectory.frequency"], m["trajectory.orientation_amplitude_deg"]),
        "%g mm / %g°" % (1e3 * m["ik.tolerance.position"], m["ik.tolerance.orientation_deg"]),
        "%g" % m["stabilizer.omega"], "%g" % (1.0 / m["control.substeps"]),
        " ".join(PHASE[p] for p in m["trajectory.phase"]),
        "yes" if "faults.noise.position" in m else "no", short,
        "%.3f" % float(r["worst_err_over_tol_plant"]), r["samples_outside_band.reference"], r["qp.relaxed_cycles"],
        "%.2f" % (1e3 * float(r["joint_limits.max_violation_plant"])), "%.3f" % float(r["base.max_tilt"])]
print("%d of %d pass" % (passed, len(runs)))
if rows:
    print(header)
    print("|" + "---|" * 14)
for k, c in rows.items():
    print("| %s | %s |" % (k, " | ".join(c)))
doc = open(src + "/docs/fidelity.md").read().split("\n")
bad = []
count = "%d of %d members pass" % (passed, len(runs))
if not any(count in line for line in doc):
    bad.append("docs/fidelity.md does not say \"%s\"" % count)
# the failures' table: required when a member fails; where none does, docs/fidelity.md has none
if header not in doc and rows:
    sys.exit("FAIL: docs/fidelity.md has no table with the header above")
documented = {}
for line in doc[doc.index(header) + 2:] if header in doc else []:
    if not line.startswith("| m"):
        break
    cols = [c.strip() for c in line.strip("|").split("|")]
    documented[cols[0]] = cols[1:]
names = [n.strip() for n in header.strip("|").split("|")[1:]]
for k in sorted(set(rows) | set(documented)):
    if k not in rows or k not in documented:
        bad.append("%s: fails in %s only" % (k, "the sweep" if k in rows else "docs/fidelity.md"))
        continue
    for i, (got, want) in enumerate(zip(rows[k], documented[k])):
        if names[i].startswith("worst"):
            ok = abs(float(got) - float(want)) <= 0.01
        elif names[i].startswith("joint") or names[i].startswith("base"):
            ok = abs(float(got) - float(want)) <= (0.02 if names[i].startswith("joint") else 0.005)
        else:
            ok = got == want
        if not ok:
            bad.append("%s, %s: the sweep gives %s, docs/fidelity.md says %s" % (k, names[i], got, want))
if bad:
    print("\n".join(["FAIL:"] + bad))
    sys.exit(1)
print("the sample's table matches docs/fidelity.md")
PY
