#!/usr/bin/env bash
# SIGINT (and SIGTERM) half-way through a run with --video: exit 130 (143), the log is complete up to
# the stop, the summary says interrupted, and ffprobe reads every frame of the video.
# usage: interrupt.sh DUET SCENARIO OUT_DIR SIGNAL EXPECTED_EXIT
set -u
duet=$1 scenario=$2 out=$3 sig=$4 expected=$5
rm -rf "$out"
"$duet" run "$scenario" --video --fps 10 --width 320 --height 240 --quiet --out "$out" &
pid=$!
# wait until the run has logged a few simulated seconds, then interrupt it
for _ in $(seq 1 600); do
  [[ -f "$out/log.csv" ]] && (($(wc -l < "$out/log.csv") > 3000)) && break
  sleep 0.1
done
kill -"$sig" "$pid"
wait "$pid"
rc=$?
fail() { echo "interrupt.sh: $*"; exit 1; }
((rc == expected)) || fail "exit $rc, expected $expected"
grep -q '"interrupted": true' "$out/summary.json" || fail "summary does not say interrupted"
rows=$(($(wc -l < "$out/log.csv") - 1))
cycles=$(/usr/bin/python3 -c "import json; print(json.load(open('$out/summary.json'))['cycles'])")
((rows == cycles)) || fail "log has $rows rows, summary $cycles cycles"
frames=$(ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 "$out/video.mp4")
summary_frames=$(/usr/bin/python3 -c "import json; print(json.load(open('$out/summary.json'))['render']['frames'])")
((frames > 0 && frames == summary_frames)) || fail "video has $frames frames, summary $summary_frames"
echo "interrupted after $cycles cycles: exit $rc, $rows log rows, $frames video frames"
