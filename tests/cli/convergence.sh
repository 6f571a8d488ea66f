#!/usr/bin/env bash
# Convergence with the physics step (docs/fidelity.md): the scenario at plant steps of 1, 0.5, 0.25
# and 0.1 ms (control.substeps 1, 2, 4, 10; control still at Δt) gives the same plant figures as at
# 0.1 ms, within a stated tolerance: the largest relative error per axis within TOL_P m / TOL_O deg,
# the largest joint-limit overrun within 0.1 mrad and, with an object, the mean, min and max of the
# measured force within TOL_F of the commanded force (a fraction; '-' leaves the force out). Each run
# must also pass its own expect: lines.
# usage: convergence.sh DUET SCENARIO OUT_DIR TOL_P TOL_O TOL_F [--set KEY=VALUE ...]
set -euo pipefail
duet=$1 scenario=$2 out=$3 tol_p=$4 tol_o=$5 tol_f=$6
shift 6
rm -rf "$out"
for sub in 1 2 4 10; do
  "$duet" run "$scenario" --quiet --no-timing --out "$out/sub$sub" --set control.substeps=$sub "$@" ||
    { echo "FAIL: the run at substeps=$sub did not pass its expect: lines (exit $?)"; exit 1; }
done
/usr/bin/python3 - "$out" "$tol_p" "$tol_o" "$tol_f" <<'PY'
import json, sys
out, tol_p, tol_o = sys.argv[1], float(sys.argv[2]), float(sys.argv[3])
tol_f = float(sys.argv[4]) if sys.argv[4] != "-" else 0.0
runs = {sub: json.load(open(f"{out}/sub{sub}/summary.json")) for sub in (1, 2, 4, 10)}
fine = runs[10]
ok = True
def report(name, values, tol):
    global ok
    worst = max(abs(v - values[10]) for v in values.values())
    verdict = "ok" if worst <= tol else "FAIL"
    ok = ok and worst <= tol
    print(f"{name:34s} " + "  ".join(f"{1.0 / s:4.2f} ms: {values[s]:10.5f}" for s in (1, 2, 4, 10)) +
          f"   largest difference {worst:.2e} (tolerance {tol:g}) {verdict}")
for i, axis in enumerate(("x", "y", "z", "rx", "ry", "rz")):
    tol = tol_p if i < 3 else tol_o
    report(f"plant max |error| {axis} ({'m' if i < 3 else 'deg'})",
           {s: r["relative_error"]["plant"]["max_abs"][i] for s, r in runs.items()}, tol)
report("joint limits, plant overrun (rad)", {s: r["joint_limits"]["max_violation_plant"] for s, r in runs.items()}, 1e-4)
force = fine.get("object", {}).get("force", {})
if "measured" in force and sys.argv[4] != "-":
    fc = force["commanded"]
    for q in ("mean", "min", "max"):
        report(f"object force {q} (N)", {s: r["object"]["force"]["measured"][q] for s, r in runs.items()}, tol_f * fc)
    # the median is printed, not judged: where the force sits at two levels for about half the
    # measured time each (E2 press: holding 9.75 N, carrying 10.2 N) it jumps between them with a
    # small change of either share, a property of the statistic, not of the plant (docs/fidelity.md)
    print("object force median (N), not judged " +
          "  ".join(f"{1.0 / s:4.2f} ms: {r['object']['force']['measured']['median']:10.5f}" for s, r in runs.items()))
sys.exit(0 if ok else 1)
PY
