#!/usr/bin/env bash
# duet compare: exits 0, writes comparison.csv/json/md and the figures, and the same command twice
# gives the same comparison.csv byte for byte apart from the timing columns (qp_solve_*_us).
# usage: compare.sh DUET SOURCE_DIR OUT_DIR SCENARIO...
set -euo pipefail
duet=$1 src=$2 out=$3
shift 3
rm -rf "$out"
"$duet" compare "$@" --out "$out/a"
"$duet" compare "$@" --out "$out/b"
for f in comparison.csv comparison.json comparison.md; do
  [[ -s "$out/a/$f" ]] || { echo "FAIL: $out/a/$f missing or empty"; exit 1; }
done
# the columns but the timing ones, by name from comparison.json
strip() {
  /usr/bin/python3 - "$1" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
timing = set(json.load(open(os.path.join(d, "comparison.json")))["timing_columns"])
rows = list(csv.reader(open(os.path.join(d, "comparison.csv"))))
keep = [i for i, c in enumerate(rows[0]) if c not in timing]
for r in rows:
    print(",".join(r[i] for i in keep))
PY
}
a=$(strip "$out/a") b=$(strip "$out/b")
echo "$a"
[[ "$a" == "$b" ]] || { echo "FAIL: the same comparison twice gave different rows"; diff <(echo "$a") <(echo "$b"); exit 1; }
rows=$(($(wc -l < "$out/a/comparison.csv") - 1))
[[ $rows -eq $(($# * 5)) ]] || { echo "FAIL: $rows rows for $# scenarios x 5 methods"; exit 1; }
/usr/bin/python3 "$src/scripts/plot_compare.py" "$out/a"
[[ -s "$out/a/comparison_time.png" && -s "$out/a/comparison_bars.png" ]] || { echo "FAIL: no figures"; exit 1; }
echo "same rows twice apart from timing; $rows runs; figures written"
