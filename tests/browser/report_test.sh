#!/usr/bin/env bash
# report_test.sh DUET SOURCE_DIR OUT_DIR: runs E1 (12 s of its 103, for cost), E2 tension (whole) and a
# two-method comparison (reach, whole: 12 s), each with duet's report, a sweep folder of two of
# them, and the index of all; then opens every
# page in headless chromium (check_report.js): verdicts against summary.json, charts drawn, video
# plays and seeks from a click on a chart, links resolve, no console error, screenshots not blank.
set -euo pipefail
duet=$1 src=$2 out=$3
here=$src/tests/browser
chromium=${DUET_CHROMIUM:-/usr/bin/chromium}
[[ -x $chromium ]] || { echo "FAIL: no $chromium (scripts/setup installs Debian's chromium)"; exit 1; }
if [[ ! -d $here/node_modules/puppeteer-core ]]; then
  (cd "$here" && npm ci --no-audit --no-fund)
fi
rm -rf "$out"
mkdir -p "$out"
cd "$src"
# a run whose expect: lines fail (exit 1) still has a report; only 0 and 1 are runs that finished
run() { "$duet" run "$@" --quiet --report || (($? == 1)); }
# E1 logs its joint speeds (log.joint_speeds): its page draws the torques against the T-N curve at speed
run scenarios/e1_tracking_constrained.yaml --out "$out/e1" --set duration=12 --set log.joint_speeds=true --video --fps 10
run scenarios/e2_tension_constrained.yaml --out "$out/e2" --video --fps 10
"$duet" compare scenarios/compare/reach.yaml --methods constrained,weighted --jobs 2 --out "$out/compare"
"$duet" report "$out/compare"
# a sweep folder as `duet sweep collect` leaves it: sweep.json's rows name their run's folder, by a
# field or through the manifest runs.jsonl (the two runs above stand in for the sweep's)
mkdir -p "$out/sweep/runs"
ln -s ../../e1 "$out/sweep/runs/0"
ln -s ../../e2 "$out/sweep/runs/1"
cat > "$out/sweep/sweep.json" <<'JSON'
{"name": "two", "columns": ["id", "scenario", "method", "expect_pass", "worst_err_over_tol_reference", "out"],
 "axes": [{"name": "scenario", "labels": ["e1_tracking_constrained", "e2_tension_constrained"]},
          {"name": "method", "labels": ["constrained"]}],
 "map": {"x": "method", "y": "scenario"},
 "rows": [{"id": 0, "out": "runs/0", "scenario": "e1_tracking_constrained", "method": "constrained",
           "expect_pass": true, "worst_err_over_tol_reference": 0.5},
          {"id": 1, "scenario": "e2_tension_constrained", "method": "constrained",
           "expect_pass": true, "worst_err_over_tol_reference": 0.99}]}
JSON
echo '{"id": 1, "out": "runs/1"}' > "$out/sweep/runs.jsonl"
"$duet" report "$out/sweep"
"$duet" report "$out" --out "$out/index.html"
# E1's small video is embedded in its page; E2's is referenced beside it, the path a video over
# 1 MiB takes (after the index, which writes every page again)
"$duet" report "$out/e2" --embed-video-max 0
node "$here/check_report.js" --chromium "$chromium" --out "$out/screenshots" \
  run:e1:"$out/e1" run:e2:"$out/e2" run:compare_reach_weighted:"$out/compare/runs/reach/weighted" \
  collection:comparison:"$out/compare/report.html":2 collection:sweep:"$out/sweep/report.html":2 \
  collection:index:"$out/index.html":4
