#!/usr/bin/env bash
# Memory stays flat over a long run: the peak resident set of a 1,000 s run is within 5 % of a
# 100 s run's (summary.json resources.peak_rss_mb, from getrusage). The log keeps every 100th cycle
# (the disk is spared, the memory is what is measured) and the controller runs at 500 Hz
# (control.dt = 2 ms) to halve the test's time: 500,000 cycles are as many as any growth needs.
# usage: memory.sh DUET SCENARIO OUT_DIR
set -euo pipefail
duet=$1 scenario=$2 out=$3
rm -rf "$out"
for d in 100 1000; do
  # exit 1 (an expect: line failed) is still a complete run; 2 and above are not
  rc=0
  "$duet" run "$scenario" --quiet --no-timing --set duration=$d --set control.dt=0.002 --set log.every=100 --out "$out/$d" || rc=$?
  (( rc <= 1 )) || { echo "FAIL: the $d s run exited $rc"; exit 1; }
done
python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
short = json.load(open(f"{out}/100/summary.json"))["resources"]["peak_rss_mb"]
long = json.load(open(f"{out}/1000/summary.json"))["resources"]["peak_rss_mb"]
growth = long / short - 1.0
print(f"peak RSS: 100 s run {short:.1f} MB, 1000 s run {long:.1f} MB, growth {100 * growth:+.2f} % (limit +5 %)")
sys.exit(0 if growth <= 0.05 else 1)
PY
