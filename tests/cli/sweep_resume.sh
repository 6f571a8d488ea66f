#!/usr/bin/env bash
# duet sweep through GNU parallel, killed half-way and resumed: the resume runs exactly the runs
# that were not complete (interrupted, killed before their summary, never started) and leaves the
# complete ones untouched; a run-one writes what `duet run` writes (the same log.csv, scenario.yaml);
# the manifest is the grid product in order; collect's rows agree with the summaries.
# Runs lost after the sweep (their folders removed) are rerun, alone, through --sshloginfile.
# usage: sweep_resume.sh DUET SWEEP_FILE OUT_DIR   (SWEEP_FILE: tests/data/sweeps/short_24.yaml)
set -euo pipefail
duet=$1 sweep=$2 out=$3
command -v parallel >/dev/null || { echo "SKIP: GNU parallel is not installed (Debian package parallel: scripts/setup)"; exit 77; }
rm -rf "$out"
mkdir -p "$out"
dir=$out/sweep
"$duet" sweep plan "$sweep" --out "$dir"
total=$(wc -l < "$dir/runs.jsonl")
# the grid product of short_24.yaml written out here: tolerance (slowest) x method x seed (fastest),
# the sweep's set: first; each run's folder runs/NNNN
/usr/bin/python3 - "$dir/runs.jsonl" <<'PY'
import json, sys
runs = [json.loads(l) for l in open(sys.argv[1])]
fixed = ["duration=3", "phases.0.duration=0.5", "log.every=10", "faults.noise.position=1.0e-4"]
tol = [["ik.tolerance.position=0.005", "ik.tolerance.orientation_deg=1"],
       ["ik.tolerance.position=0.01", "ik.tolerance.orientation_deg=1.5"],
       ["ik.tolerance.position=0.015", "ik.tolerance.orientation_deg=2"]]
expected = [fixed + t + ["ik.method=" + m, "seed=%d" % s] for t in tol for m in ("constrained", "weighted") for s in (1, 2, 3, 4)]
assert len(runs) == 24, len(runs)
for i, (r, e) in enumerate(zip(runs, expected)):
    assert r["id"] == i and r["overrides"] == e and r["out"] == "runs/%04d" % i, (i, r, e)
    assert r["seed"] == int(e[-1].split("=")[1]), r
print("manifest: the 24 runs in grid order, with their overrides and seeds")
PY

# run 0 by hand with `duet run` and the manifest's overrides: run-one must give the same files
/usr/bin/python3 - "$dir/runs.jsonl" > "$out/run0.args" <<'PY'
import json, sys
r = json.loads(open(sys.argv[1]).readline())
print(r["scenario"])
for o in r["overrides"]:
    print("--set"); print(o)
PY
mapfile -t args < "$out/run0.args"
"$duet" run "${args[@]}" --quiet --no-timing --out "$out/by_hand"

# states of the runs, from their summaries (independently of duet sweep status)
states() {
  /usr/bin/python3 - "$dir" "$total" <<'PY'
import json, os, sys
d, n = sys.argv[1], int(sys.argv[2])
for i in range(n):
    p = os.path.join(d, "runs", "%04d" % i, "summary.json")
    try:
        s = json.load(open(p))
        state = "interrupted" if s["interrupted"] else "complete"
    except (OSError, ValueError):
        state = "missing"
    print(i, state)
PY
}
complete_count() { { find "$dir/runs" -name summary.json 2>/dev/null || true; } | wc -l; }

# a run inside its loop: its log written, its summary not yet
one_running() {
  local d
  for d in "$dir"/runs/*/; do  # (no folder yet: the literal pattern, which holds no log.csv)
    [[ -f "$d/log.csv" && ! -f "$d/summary.json" ]] && return 0
  done
  return 1
}

# the sweep in its own session; SIGTERM to duet sweep parallel alone once a quarter of the runs are
# done and a run is inside its loop (or, failing that, three quarters done): duet passes it on to
# parallel, parallel to its runs (each in its own process group), and duet returns, 143, only once
# they have all stopped, those inside their loop having written an interrupted summary
setsid "$duet" sweep parallel "$dir" --jobs 2 > "$out/first.out" 2>&1 &
pid=$!
for _ in $(seq 6000); do
  n=$(complete_count)
  (( (n >= total / 4 && n < total) )) && one_running && break
  (( n >= 3 * total / 4 )) && break
  sleep 0.01
done
kill -TERM "$pid"
code=0
wait "$pid" || code=$?
[[ $code -eq 143 ]] || { cat "$out/first.out"; echo "FAIL: duet sweep parallel exited $code after SIGTERM, not 143"; exit 1; }
for c in /proc/[0-9]*/cmdline; do  # (procps' pgrep need not be installed)
  if tr '\0' ' ' < "$c" 2>/dev/null | grep -qF "sweep run-one $dir "; then
    echo "FAIL: a run still going after duet sweep parallel returned: $c"; exit 1
  fi
done
states > "$out/before.txt"
done_before=$(grep -c ' complete$' "$out/before.txt" || true)
interrupted_before=$(grep -c ' interrupted$' "$out/before.txt" || true)
echo "killed: $done_before complete, $interrupted_before interrupted, $((total - done_before - interrupted_before)) not written of $total"
(( done_before > 0 && done_before < total )) || { echo "FAIL: the kill did not land half-way ($done_before of $total complete)"; exit 1; }
(( interrupted_before > 0 )) || { echo "FAIL: no run was interrupted inside its loop (none left an interrupted summary)"; exit 1; }
for i in $(awk '$2 == "complete" {print $1}' "$out/before.txt"); do
  sha256sum "$dir/runs/$(printf %04d "$i")/summary.json"
done > "$out/complete_before.sha"

touch "$out/marker"
sleep 0.05
"$duet" sweep parallel "$dir" --jobs 2 > "$out/resume.out" 2>&1 || { cat "$out/resume.out"; echo "FAIL: the resume did not complete the sweep"; exit 1; }
states > "$out/after.txt"
rerun=$(find "$dir/runs" -name summary.json -newer "$out/marker" | wc -l)
echo "resumed: $rerun runs rerun"
[[ $(grep -c ' complete$' "$out/after.txt") -eq $total ]] || { echo "FAIL: not every run is complete after the resume"; cat "$out/after.txt"; exit 1; }
[[ $rerun -eq $((total - done_before)) ]] || { echo "FAIL: the resume ran $rerun runs, $((total - done_before)) were not complete"; exit 1; }
sha256sum --quiet -c "$out/complete_before.sha" || { echo "FAIL: the resume rewrote a complete run"; exit 1; }
"$duet" sweep status "$dir"

# run-one = duet run
for f in log.csv scenario.yaml; do
  cmp "$out/by_hand/$f" "$dir/runs/0000/$f" || { echo "FAIL: run-one's $f differs from duet run's"; exit 1; }
done
echo "run-one wrote what duet run writes (log.csv, scenario.yaml)"

# collect: each row's worst max|error|/tolerance and verdict recomputed from the run's summary.json
"$duet" sweep collect "$dir" --no-maps
/usr/bin/python3 - "$dir" <<'PY'
import csv, json, os, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(os.path.join(d, "sweep.csv"))))
assert len(rows) == 24, len(rows)
for r in rows:
    s = json.load(open(os.path.join(d, r["out"], "summary.json")))
    assert r["state"] == "complete" and int(r["exit_code"]) == s["exit_code"], r
    assert (r["expect_pass"] == "true") == all(v["pass"] for v in s["verdict"]), r
    for where in ("reference", "plant"):
        worst = max(e / t for e, t in zip(s["relative_error"][where]["max_abs"], s["tolerance"]))
        got = float(r["worst_err_over_tol_" + where])
        assert abs(got - worst) <= 1e-5 * worst, (r["id"], where, got, worst)
        assert int(r["outside_band_" + where]) == s["samples_outside_band"][where], r
    assert float(r["tracking.primary_rms_position"]) == float("%.6g" % s["tracking"]["primary_rms_position"]), r
print("collect: the 24 rows agree with the summaries")
PY

# two run folders lost after the sweep finished (the joblog holds them as done): the next resume,
# through --sshloginfile with this machine alone (':', two at a time), reruns those two and no other
rm -r "$dir/runs/0002" "$dir/runs/0013"
echo "2/:" > "$out/machines.txt"
touch "$out/marker2"
sleep 0.05
"$duet" sweep parallel "$dir" --sshloginfile "$out/machines.txt" > "$out/resume2.out" 2>&1 ||
  { cat "$out/resume2.out"; echo "FAIL: the second resume did not complete the sweep"; exit 1; }
rerun=$(find "$dir/runs" -name summary.json -newer "$out/marker2" -printf '%h\n' | sort | xargs -n1 basename | tr '\n' ' ')
[[ "$rerun" == "0002 0013 " ]] || { echo "FAIL: the second resume reran '$rerun', not 0002 0013"; exit 1; }
[[ -f "$dir/parallel.joblog.old" ]] || { echo "FAIL: the stale joblog was not set aside"; exit 1; }
echo "lost runs 2 and 13: rerun, alone, through --sshloginfile"
