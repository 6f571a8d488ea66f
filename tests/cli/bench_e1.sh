#!/usr/bin/env bash
# duet bench e1 on a short run: it exits 0 and its figures agree with each other (each ratio is the
# closed loop's real-time factor, by the wall or by both threads' CPU time, over bare MuJoCo's; a
# cycle takes longer than its QP solve). Speed itself is not asserted: the machines are shared.
# usage: bench_e1.sh DUET
set -euo pipefail
duet=$1
out=$("$duet" bench e1 --duration 4 --json)
echo "$out"
/usr/bin/python3 - "$out" <<'PY'
import json, math, sys
d = json.loads(sys.argv[1])
bare, loop, cpu = d["bare_mujoco_realtime_factor"], d["closed_loop_realtime_factor"], d["closed_loop_cpu_realtime_factor"]
assert d["duration_s"] == 4.0 and d["timestep_s"] == 0.001, d
assert bare > 0 and loop > 0 and cpu > 0, d
assert math.isclose(d["ratio"], loop / bare, rel_tol=1e-12), d
assert math.isclose(d["cpu_ratio"], cpu / bare, rel_tol=1e-12), d
assert d["cycle_us_median"] > d["qp_solve_us_median"] > 0, d
print("bench e1: figures consistent")
PY
