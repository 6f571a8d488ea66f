# shellcheck shell=bash
# Sourced by the tests that run a whole sweep and judge its table (corners.sh, sample.sh).

# exit 77 (CTest's SKIP_RETURN_CODE) where GNU parallel is missing
require_parallel() {
  command -v parallel >/dev/null || { echo "SKIP: GNU parallel is not installed (Debian package parallel: scripts/setup)"; exit 77; }
}

# sweep_in_full DUET SWEEP_FILE OUT_DIR: plan into OUT_DIR (emptied first), run every run through
# GNU parallel (its log in OUT_DIR.parallel.log), collect OUT_DIR/sweep.csv
sweep_in_full() {
  local duet=$1 sweep=$2 out=$3
  rm -rf "$out"
  "$duet" sweep plan "$sweep" --out "$out" >/dev/null
  # expect: failures are findings here, not errors: parallel exits non-zero when a run fails its lines
  "$duet" sweep parallel "$out" >"$out.parallel.log" 2>&1 || true
  "$duet" sweep collect "$out" >/dev/null
}
