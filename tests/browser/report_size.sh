#!/usr/bin/env bash
# report_size.sh DUET RUN_DIR MAX_BYTES: duet report RUN_DIR writes a page below MAX_BYTES (the run's
# video, if any, is left beside it: the size is the page's own)
set -euo pipefail
duet=$1 run=$2 max=$3
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# the run folder without its video: the page is measured as it is without one
for f in summary.json scenario.yaml log.csv; do ln -s "$(realpath "$run/$f")" "$out/$f"; done
"$duet" report "$out" --out "$out/report.html"
size=$(stat -c %s "$out/report.html")
rows=$(($(wc -l < "$run/log.csv") - 1))
echo "report.html of $run ($rows log rows): $size bytes (limit $max)"
((size < max)) || { echo "FAIL: report.html is $size bytes, not under $max"; exit 1; }
