#!/usr/bin/python3
"""E2 figures: commanded against measured force and the relative error, tension and press, both modes.

Usage: scripts/plot_e2.py RUN_DIR... [--out e2.png]

Each RUN_DIR is a `duet run` results folder (summary.json, log.csv) of an E2 scenario. Left: the
measured force (median, bars from min to max over the measure phases) against the commanded f, per
object and mode; the diagonal is F = f. Right: the relative error F/f − 1 with the ±25 % band. A
second figure (<out>_time.png) shows the measured force over time for every run.
"""
import argparse
import csv
import json
import pathlib
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(run):
    run = pathlib.Path(run)
    s = json.loads((run / "summary.json").read_text())
    if "object" not in s or "measured" not in s["object"].get("force", {}):
        sys.exit(f"{run}: no object force in summary.json (not an E2 run?)")
    t, f, ph = [], [], []
    with open(run / "log.csv") as fh:
        for row in csv.DictReader(fh):
            t.append(float(row["t"]))
            f.append(float(row["obj_force"]))
            ph.append(int(row["phase"]))
    s["mode"] = scenario_mode(run) or s["mode"]
    return s, t, f


def scenario_mode(run):
    """ik.mode of the run's resolved scenario.yaml: summary.json's mode is the one at the end of the run
    (an E2 release phase switches to task)."""
    path = run / "scenario.yaml"
    if not path.exists():
        return None
    in_ik = False
    for line in path.read_text().splitlines():
        if re.match(r"^\S", line):
            in_ik = line.startswith("ik:")
        elif in_ik and (m := re.match(r"^  mode:\s*(\w+)", line)):
            return m.group(1)
    return None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--out", default="e2.png")
    a = ap.parse_args()
    runs = [(r, *load(r)) for r in a.runs]

    fig, (ax_f, ax_e) = plt.subplots(1, 2, figsize=(11, 4.5))
    styles = {("strip", "constrained"): ("tab:blue", "o"), ("strip", "task"): ("tab:cyan", "x"),
              ("boxes", "constrained"): ("tab:red", "s"), ("boxes", "task"): ("tab:orange", "+")}
    labelled = set()
    fmax = 1.0
    for _, s, _, _ in runs:
        o = s["object"]
        key = (o["type"], s["mode"])
        color, marker = styles.get(key, ("k", "."))
        fc = o["force"]["commanded"]
        m = o["force"]["measured"]
        e = o["force"]["relative_error"]
        label = None if key in labelled else f"{'tension' if key[0] == 'strip' else 'press'}, {key[1]}"
        labelled.add(key)
        x = fc * (0.98 if s["mode"] == "constrained" else 1.02)  # side by side at the same f
        ax_f.errorbar([x], [m["median"]], yerr=[[m["median"] - m["min"]], [m["max"] - m["median"]]],
                      color=color, marker=marker, capsize=3, linestyle="none", label=label)
        ax_e.errorbar([x], [100 * e["median"]], yerr=[[100 * (e["median"] - e["min"])], [100 * (e["max"] - e["median"])]],
                      color=color, marker=marker, capsize=3, linestyle="none", label=label)
        if o.get("dropped") or o.get("torn"):  # the object failed: say when
            what = "drop" if o.get("dropped") else "torn"
            when = o.get("drop_time") if o.get("dropped") else o.get("tear_time")
            ax_e.annotate(f"{what} {when:.1f} s", (x, 100 * e["median"]), textcoords="offset points",
                          xytext=(6, -12), fontsize=7, color=color)
        fmax = max(fmax, fc, min(m["max"], 3 * fc))
    ax_f.plot([0, fmax], [0, fmax], "k--", lw=0.8, label="F = f")
    ax_f.set_xlabel("commanded f [N]")
    ax_f.set_ylabel("measured F [N] (median, min–max)")
    ax_f.set_ylim(0, 1.5 * fmax)
    ax_f.legend(fontsize=8)
    ax_e.axhspan(-25, 25, color="0.9", label="±25 %")
    ax_e.axhline(0, color="k", lw=0.8)
    ax_e.set_xlabel("commanded f [N]")
    ax_e.set_ylabel("relative error F/f − 1 [%]")
    ax_e.set_ylim(-110, 150)
    ax_e.legend(fontsize=8)
    fig.suptitle("E2: commanded against measured force over the measure phases")
    if len({s["object"]["type"] for _, s, _, _ in runs}) == 1:  # one object: name it
        kind = "tension (strip)" if runs[0][1]["object"]["type"] == "strip" else "pressing (three boxes)"
        fig.suptitle(f"E2 {kind}: commanded against measured force over the measure phases")
    fig.tight_layout()
    fig.savefig(a.out, dpi=120)

    out = pathlib.Path(a.out)
    fig2, ax = plt.subplots(figsize=(11, 4.5))
    for r, s, t, f in runs:
        o = s["object"]
        ax.plot(t, f, lw=0.8, label=f"{s['scenario']} f={o['force']['commanded']:g} N")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("measured force [N]")
    ax.legend(fontsize=7, ncol=2)
    fig2.tight_layout()
    fig2.savefig(out.with_name(out.stem + "_time" + out.suffix), dpi=120)


if __name__ == "__main__":
    main()
