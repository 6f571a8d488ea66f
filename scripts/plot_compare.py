#!/usr/bin/python3
"""Draw the figures of a `duet compare` folder (docs/comparison.md).

usage: scripts/plot_compare.py COMPARE_DIR [--level reference|plant]

COMPARE_DIR/comparison_time.png: per scenario (one row of panels), the worst relative-pose error
over the six axes as a fraction of its tolerance, max_i |err_i| / Δd_i, against time, one line per
method (from each run's log.csv, every log.every-th cycle); 1 is the band's edge.
COMPARE_DIR/comparison_bars.png: max |error| / tolerance per method and scenario (the worst axis,
from comparison.csv), log scale, the band's edge drawn at 1. With --level plant the same at the
MuJoCo plant, as comparison_time_plant.png and comparison_bars_plant.png.
Uses Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

AXES = ["x", "y", "z", "rx", "ry", "rz"]


def worst_over_time(run_dir, level):
    """t and max_i |err_i| / tol_i of one run's log (orientation columns in rad, tolerance in deg)."""
    log = os.path.join(run_dir, "log.csv")
    with open(os.path.join(run_dir, "summary.json")) as f:
        tol = np.array(json.load(f)["tolerance"], dtype=float)
    tol[3:] = np.radians(tol[3:])
    with open(log) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(log, delimiter=",", skiprows=1, ndmin=2, usecols=[header.index("t")] +
                      [header.index(f"err_{'ref' if level == 'reference' else 'plant'}_{a}") for a in AXES])
    return data[:, 0], (np.abs(data[:, 1:]) / tol).max(axis=1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("compare_dir")
    ap.add_argument("--level", choices=["reference", "plant"], default="reference")
    a = ap.parse_args()
    table = os.path.join(a.compare_dir, "comparison.csv")
    if not os.path.exists(table):
        sys.exit(f"plot_compare: {table}: no such file")
    with open(table) as f:
        rows = [r for r in csv.DictReader(f) if r["finished"] == "true"]
    scenarios = list(dict.fromkeys(r["scenario"] for r in rows))
    methods = list(dict.fromkeys(r["method"] for r in rows))
    colors = {m: plt.cm.tab10(i) for i, m in enumerate(methods)}

    fig, axs = plt.subplots(len(scenarios), 1, figsize=(10, 2.6 * len(scenarios)), squeeze=False)
    for ax, sc in zip(axs[:, 0], scenarios):
        for m in methods:
            run = os.path.join(a.compare_dir, "runs", sc, m)
            if not os.path.exists(os.path.join(run, "log.csv")):
                continue
            t, e = worst_over_time(run, a.level)
            ax.semilogy(t, np.maximum(e, 1e-6), color=colors[m], lw=1, label=m)
        ax.axhline(1.0, color="k", ls="--", lw=0.8)
        ax.set_title(f"{sc}: worst relative-pose error / tolerance ({a.level})", fontsize=9)
        ax.set_ylabel("max |err| / Δd")
        ax.set_ylim(1e-6, None)
    axs[-1, 0].set_xlabel("t (s)")
    axs[0, 0].legend(fontsize=7, ncol=len(methods), loc="lower center", bbox_to_anchor=(0.5, 1.12))
    fig.tight_layout()
    suffix = "" if a.level == "reference" else "_plant"
    fig.savefig(os.path.join(a.compare_dir, f"comparison_time{suffix}.png"), dpi=110)

    fig, ax = plt.subplots(figsize=(10, 4))
    width = 0.8 / max(1, len(methods))
    for j, m in enumerate(methods):
        vals = []
        for sc in scenarios:
            r = next((r for r in rows if r["scenario"] == sc and r["method"] == m), None)
            vals.append(max(float(r[f"max_err_over_tol_{a.level}_{x}"]) for x in AXES) if r else np.nan)
        ax.bar(np.arange(len(scenarios)) + (j - (len(methods) - 1) / 2) * width, np.maximum(vals, 1e-6), width,
               color=colors[m], label=m)
    ax.axhline(1.0, color="k", ls="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_xticks(np.arange(len(scenarios)), scenarios)
    ax.set_ylabel(f"max |err| / Δd ({a.level}, worst axis)")
    ax.legend(fontsize=8, ncol=len(methods))
    fig.tight_layout()
    fig.savefig(os.path.join(a.compare_dir, f"comparison_bars{suffix}.png"), dpi=110)


if __name__ == "__main__":
    main()
