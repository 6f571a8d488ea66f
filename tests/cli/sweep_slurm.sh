#!/usr/bin/env bash
# duet sweep on Slurm for real: a one-node cluster on this machine (scripts/slurm-localhost: munged,
# slurmctld, slurmd under OUT_DIR), the sweep submitted as a job array, waited for, collected; the
# same sweep through GNU parallel gives the same log.csv (no timing columns) run by run, and the
# same sweep.csv. Then three runs' summaries are removed: `duet sweep slurm` submits those three
# alone. The daemons this test started are stopped on exit. Exit 77 (skipped) only when the
# cluster cannot start, with the reason.
# usage: sweep_slurm.sh DUET SOURCE_DIR SWEEP_FILE OUT_DIR
set -euo pipefail
duet=$1 src=$2 sweep=$3 out=$4
rm -rf "$out"
mkdir -p "$out"
cluster=$out/cluster
trap '"$src/scripts/slurm-localhost" stop "$cluster"' EXIT
rc=0
conf=$("$src/scripts/slurm-localhost" start "$cluster") || rc=$?
if (( rc == 77 )); then echo "SKIP: the one-node Slurm cluster did not start (above: why)"; exit 77; fi
(( rc == 0 )) || { echo "FAIL: scripts/slurm-localhost start exited $rc"; exit 1; }
eval "$conf"
sinfo

"$duet" sweep plan "$sweep" --out "$out/parallel"
"$duet" sweep plan "$sweep" --out "$out/slurm"
total=$(wc -l < "$out/slurm/runs.jsonl")

# waits for Slurm job $1 to leave the queue, then for every run of the slurm folder to be complete
wait_job() {
  for _ in $(seq 1200); do
    [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] && break
    sleep 0.25
  done
  [[ -z $(squeue -h -j "$1" 2>/dev/null) ]] || { echo "FAIL: job $1 still queued after 300 s"; squeue; exit 1; }
  "$duet" sweep status "$out/slurm" || { echo "FAIL: job $1 left runs not complete"; tail -n 5 "$out"/slurm/slurm/*.out; exit 1; }
}

job=$("$duet" sweep slurm "$out/slurm" --max-running 2 --time 00:10:00 --submit)
echo "submitted job array $job"
"$duet" sweep parallel "$out/parallel" --jobs 2 > "$out/parallel.out" 2>&1
wait_job "$job"
[[ $(ls "$out"/slurm/slurm/*.out | wc -l) -eq $total ]] || { echo "FAIL: not $total array tasks ran"; exit 1; }

same=0
for d in "$out"/parallel/runs/*/; do
  id=$(basename "$d")
  a=$(sha256sum < "$d/log.csv") b=$(sha256sum < "$out/slurm/runs/$id/log.csv")
  [[ "$a" == "$b" ]] || { echo "FAIL: run $id: log.csv differs between GNU parallel and Slurm"; exit 1; }
  same=$((same + 1))
done
[[ $same -eq $total ]] || { echo "FAIL: $same runs compared of $total"; exit 1; }
echo "the $total runs' log.csv: identical run by run through GNU parallel and Slurm"
# the logs differ between seeds (the sweep's sensor noise): the comparison is not of 24 copies
[[ $(sha256sum "$out"/slurm/runs/*/log.csv | cut -d' ' -f1 | sort -u | wc -l) -eq $total ]] ||
  { echo "FAIL: some runs of the sweep gave the same log"; exit 1; }
"$duet" sweep collect "$out/parallel" --no-maps
"$duet" sweep collect "$out/slurm"
[[ -s "$out/slurm/map.png" ]] || { echo "FAIL: no map"; exit 1; }
cmp "$out/parallel/sweep.csv" "$out/slurm/sweep.csv" || { echo "FAIL: sweep.csv differs"; exit 1; }

# resume on Slurm: the three runs without a summary, and only they, are submitted again
rm "$out"/slurm/runs/{0003,0010,0017}/summary.json
[[ $("$duet" sweep status "$out/slurm" --missing || true) == "3,10,17" ]] || { echo "FAIL: status --missing"; exit 1; }
job=$("$duet" sweep slurm "$out/slurm" --submit)
grep -qx '#SBATCH --array=3,10,17' "$out/slurm/slurm/sweep.sbatch" || { echo "FAIL: the resubmitted array is not 3,10,17"; exit 1; }
wait_job "$job"
cmp "$out/parallel/sweep.csv" <("$duet" sweep collect "$out/slurm" --no-maps >/dev/null 2>&1; cat "$out/slurm/sweep.csv") ||
  { echo "FAIL: sweep.csv differs after the resume"; exit 1; }
echo "resubmitted 3 of $total runs; the sweep complete again, the same table"
