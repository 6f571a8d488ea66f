#!/usr/bin/env bash
# The family's corners (docs/fidelity.md, "The family's corners"): sweeps/e1_family_corners.yaml in
# full (96 runs through GNU parallel), its table rebuilt from the collected sweep.csv and compared
# with the table in docs/fidelity.md: the pass counts and the relaxed cycles exactly, the worst
# plant max / tolerance within 0.01 and the joint overrun within 0.02 mrad (what another CPU's
# rounding may move); and each corner at h = 1 ms within 0.5 mm / 0.05° per axis of the same corner at
# h = 0.1 ms. The new table is printed; a mismatch names the row and the column.
# usage: corners.sh DUET SOURCE_DIR OUT_DIR
set -euo pipefail
duet=$1 src=$2 out=$3
# shellcheck source=tests/cli/sweep_in_full.sh
source "$src/tests/cli/sweep_in_full.sh"
require_parallel
sweep_in_full "$duet" "$src/sweeps/e1_family_corners.yaml" "$out"
/usr/bin/python3 - "$out/sweep.csv" "$src/docs/fidelity.md" <<'PY'
import csv, json, sys
runs = list(csv.DictReader(open(sys.argv[1])))
if len(runs) != 96 or any(r["state"] != "complete" for r in runs):
    sys.exit("corners.sh: %d runs, %d not complete" % (len(runs), sum(r["state"] != "complete" for r in runs)))
header = ("| amplitude, tolerance | without the rows: pass | worst plant max / tolerance | joint overrun (mrad) "
          "| relaxed cycles | with the rows: pass | worst plant max / tolerance | joint overrun (mrad) | relaxed cycles |")
table = {}
for a in ("0.35", "0.5"):
    for t in ("3 mm / 0.5°", "15 mm / 2°"):
        cells = []
        for b in ("false", "true"):
            g = [r for r in runs if r["balance"] == b and r["amplitude_m"] == a and r["tolerance"] == t]
            cells += ["%d of %d" % (sum(r["expect_pass"] == "true" for r in g), len(g)),
                      "%.3f" % max(float(r["worst_err_over_tol_plant"]) for r in g),
                      "%.2f" % (1e3 * max(float(r["joint_limits.max_violation_plant"]) for r in g)),
                      "%d" % max(int(r["qp.relaxed_cycles"]) for r in g)]
        table["%s m, %s" % (a, t)] = cells
print(header)
print("|---|---|---|---|---|---|---|---|---|")
for k, c in table.items():
    print("| %s | %s |" % (k, " | ".join(c)))
doc = open(sys.argv[2]).read().split("\n")
start = doc.index(header)
documented = {}
for line in doc[start + 2:start + 6]:
    cols = [c.strip() for c in line.strip("|").split("|")]
    documented[cols[0]] = cols[1:]
names = header.strip("|").split("|")[1:]
bad = []
for row, cells in table.items():
    if row not in documented:
        bad.append("%s: not in docs/fidelity.md" % row)
        continue
    for i, (got, want) in enumerate(zip(cells, documented[row])):
        column = names[i].strip()
        if "pass" in column or "relaxed" in column:
            ok = got == want
        else:
            ok = abs(float(got) - float(want)) <= (0.01 if "tolerance" in column else 0.02)
        if not ok:
            bad.append("%s, %s (column %d): the sweep gives %s, docs/fidelity.md says %s" % (row, column, i + 2, got, want))
# convergence with the physics step: each corner's plant figures at h = 1 ms against h = 0.1 ms
# (control.substeps 1 and 10), within #20's goal of 0.5 mm / 0.05° per axis
folder = sys.argv[1].rsplit("/", 1)[0]
pairs = {}
for r in runs:
    corner = tuple(r[k] for k in ("balance", "amplitude_m", "tolerance", "omega", "phase"))
    summary = json.load(open("%s/%s/summary.json" % (folder, r["out"])))
    pairs.setdefault(corner, {})[r["substeps"]] = summary["relative_error"]["plant"]["max_abs"]
largest = [0.0, 0.0]
for corner, by_step in pairs.items():
    coarse, fine = by_step["1"], by_step["10"]
    for i in range(6):
        diff = abs(coarse[i] - fine[i])
        largest[i >= 3] = max(largest[i >= 3], diff)
        if diff > (0.0005 if i < 3 else 0.05):
            bad.append("%s: the plant's max |error| on axis %d moves by %g between h = 1 and 0.1 ms" % (corner, i, diff))
print("h = 1 against 0.1 ms: the plant's max |error| within %.3f mm and %.4f deg over the %d corners"
      % (1e3 * largest[0], largest[1], len(pairs)))
if bad:
    print("\n".join(["FAIL:"] + bad))
    sys.exit(1)
print("the corners' table matches docs/fidelity.md, and every corner converges")
PY
