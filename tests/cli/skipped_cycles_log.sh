#!/usr/bin/env bash
# Skipped control cycles: their log rows carry the skip bit of `fault` and no QP figures (the IK did
# not run, so qp_status, outcome, qp_active are -1 and qp_iterations 0), while every other row has
# a real status; the summary counts the skipped cycles.
# usage: skipped_cycles_log.sh DUET SCENARIO OUT_DIR
set -u
duet=$1 scenario=$2 out=$3
rm -rf "$out"
"$duet" run "$scenario" --quiet --no-timing --out "$out" --set duration=3.2 \
  --set "faults.skip={start: 2, cycles: 7}" || { echo "skipped_cycles_log.sh: run failed"; exit 1; }
/usr/bin/python3 - "$out" <<'PY'
import csv, json, sys
out = sys.argv[1]
rows = list(csv.DictReader(open(out + "/log.csv")))
skipped = [r for r in rows if int(r["fault"]) & 8]
solved = [r for r in rows if not int(r["fault"]) & 8]
def fail(msg):
    print("skipped_cycles_log.sh:", msg); sys.exit(1)
if len(skipped) != 7: fail(f"{len(skipped)} rows with the skip bit, expected 7")
for r in skipped:
    got = (r["qp_status"], r["outcome"], r["qp_iterations"], r["qp_active"])
    if got != ("-1", "-1", "0", "-1"): fail(f"skipped row at t = {r['t']} logs {got}")
if any(int(r["qp_status"]) < 0 or int(r["outcome"]) < 0 for r in solved): fail("a solved row logs -1")
summary = json.load(open(out + "/summary.json"))
if summary["faults"]["skipped_cycles"] != 7: fail(f"summary counts {summary['faults']['skipped_cycles']}")
print(f"{len(skipped)} skipped rows without QP figures, {len(solved)} solved rows")
PY
