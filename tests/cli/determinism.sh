#!/usr/bin/env bash
# Determinism: the same scenario, seed and build give the same log.csv byte for byte (--no-timing
# leaves out the wall-clock columns); another seed gives another log (the faults' noise and packet
# loss are drawn from the seed, so the check can fail).
# usage: determinism.sh DUET SCENARIO OUT_DIR
set -euo pipefail
duet=$1 scenario=$2 out=$3
rm -rf "$out"
args=(--quiet --no-timing --set duration=8 --set faults.noise.position=1e-4 --set faults.drop_rate=0.05)
"$duet" run "$scenario" "${args[@]}" --out "$out/a"
"$duet" run "$scenario" "${args[@]}" --out "$out/b"
"$duet" run "$scenario" "${args[@]}" --set seed=2 --out "$out/c"
a=$(sha256sum < "$out/a/log.csv") b=$(sha256sum < "$out/b/log.csv") c=$(sha256sum < "$out/c/log.csv")
rows=$(wc -l < "$out/a/log.csv")
echo "log.csv, $rows lines: run a $a"
echo "                     run b $b"
echo "             seed 2: run c $c"
[[ "$a" == "$b" ]] || { echo "FAIL: the same scenario and seed gave different logs"; exit 1; }
[[ "$a" != "$c" ]] || { echo "FAIL: another seed gave the same log (the seed does not reach the faults)"; exit 1; }
echo "identical logs for the same seed, different for another"
