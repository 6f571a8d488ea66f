#!/usr/bin/env bash
# E2's spring stiffness is a property of the stabilizer it was calibrated with (docs/fidelity.md,
# "E2 and the stabilizer's stiffness"): at another stabilizer.omega, calibrate again
# (CALIBRATION: k_eff = k F / f, F the measured median force, k the calibration's own spring
# stiffness, f its commanded force) and the E2 run with k_eff on the position axes passes its own
# expect: lines. The k_eff found is printed.
# usage: recalibrate.sh DUET CALIBRATION SCENARIO OUT_DIR OMEGA
set -euo pipefail
duet=$1 calibration=$2 scenario=$3 out=$4 omega=$5
rm -rf "$out"
# the calibration's own expect: lines bound F / f for the shipped ω = 100; at another ω they may fail
# (exit 1), while a bad input (2) or a failed run (3) stops the test
rc=0
"$duet" run "$calibration" --quiet --no-timing --out "$out/calibration" --set stabilizer.omega="$omega" || rc=$?
((rc <= 1)) || { echo "FAIL: the calibration run exited $rc"; exit 1; }
stiffness=$(/usr/bin/python3 - "$out/calibration" <<'PY'
import json, re, sys
run = sys.argv[1]
summary = json.load(open(f"{run}/summary.json"))
if summary["object"].get("torn", 0) or summary["object"].get("dropped", 0):
    sys.exit("recalibrate.sh: the calibration tore the strip or dropped a box: no stiffness to read")
force = summary["object"]["force"]
# the calibration's k, from its resolved scenario: ik.spring.stiffness, a flow list of six numbers
resolved = open(f"{run}/scenario.yaml").read()
spring = re.search(r"\n  spring:\n(?:    .*\n)*?    stiffness: \[([^\]]*)\]", resolved)
if not spring:
    sys.exit("recalibrate.sh: no ik.spring.stiffness in the calibration's scenario.yaml")
k = [float(v) for v in spring.group(1).split(",")]
f = force["commanded"]
k_eff = [k[i] * force["measured"]["median"] / f for i in range(3)]
print("[" + ", ".join(f"{v:.6g}" for v in k_eff + k[3:]) + "]")
PY
)
echo "stabilizer.omega=$omega: k_eff = $stiffness"
"$duet" run "$scenario" --quiet --no-timing --out "$out/run" --set stabilizer.omega="$omega" \
  --set "ik.spring.stiffness=$stiffness" ||
  { echo "FAIL: $scenario at stabilizer.omega=$omega with k_eff = $stiffness failed its expect: lines"; exit 1; }
echo "$scenario at stabilizer.omega=$omega with the recalibrated k: its expect: lines pass"
