#!/usr/bin/python3
"""Draw the paper's Fig. 5 (a)-(d) from two duet runs of E1: `task` and `constrained`.

usage: scripts/plot_fig5.py TASK_RUN_DIR CONSTRAINED_RUN_DIR OUT.png [--level reference|plant]

(a) right-hand position, (b) right-hand orientation (rotation vector, deg) against time for the
desired sine ("reference", dotted), task (dashed) and constrained (solid); (c) relative position
error d_p - d*_p and (d) relative orientation error against time, with the +-Δd lines.
Uses Debian's python3-matplotlib and python3-numpy (run with /usr/bin/python3).
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def load(run_dir):
    path = os.path.join(run_dir, "log.csv")
    if not os.path.exists(path):
        sys.exit(f"plot_fig5: {path}: no such file")
    with open(path) as f:
        header = f.readline().strip().split(",")
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    cols = {name: data[:, i] for i, name in enumerate(header)}
    with open(os.path.join(run_dir, "summary.json")) as f:
        summary = json.load(f)
    return cols, summary


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("task")
    ap.add_argument("constrained")
    ap.add_argument("out")
    ap.add_argument("--level", choices=["reference", "plant"], default="reference",
                    help="which pose to plot: the IK reference (as the paper) or the MuJoCo plant")
    a = ap.parse_args()
    task, s_task = load(a.task)
    cons, s_cons = load(a.constrained)
    tol = np.array(s_cons["tolerance"])  # m, m, m, deg, deg, deg
    pose = "ref_r" if a.level == "reference" else "meas_r"
    err = "err_ref" if a.level == "reference" else "err_plant"
    deg = 180.0 / np.pi
    axes_names = ["x", "y", "z"]
    colors = ["tab:red", "tab:green", "tab:blue"]

    fig, ax = plt.subplots(2, 2, figsize=(13, 8), sharex=True)
    for i, n in enumerate(axes_names):
        c = colors[i]
        ax[0, 0].plot(cons["t"], cons[f"des_r_{n}"], ":", color=c, label=f"{n}-reference")
        ax[0, 0].plot(task["t"], task[f"{pose}_{n}"], "--", color=c, label=f"{n}-task")
        ax[0, 0].plot(cons["t"], cons[f"{pose}_{n}"], "-", color=c, label=f"{n}-constrained")
        ax[0, 1].plot(cons["t"], cons[f"des_r_r{n}"] * deg, ":", color=c, label=f"r{n}-reference")
        ax[0, 1].plot(task["t"], task[f"{pose}_r{n}"] * deg, "--", color=c, label=f"r{n}-task")
        ax[0, 1].plot(cons["t"], cons[f"{pose}_r{n}"] * deg, "-", color=c, label=f"r{n}-constrained")
        ax[1, 0].plot(task["t"], task[f"{err}_{n}"], "--", color=c, label=f"{n}-task")
        ax[1, 0].plot(cons["t"], cons[f"{err}_{n}"], "-", color=c, label=f"{n}-constrained")
        ax[1, 1].plot(task["t"], task[f"{err}_r{n}"] * deg, "--", color=c, label=f"r{n}-task")
        ax[1, 1].plot(cons["t"], cons[f"{err}_r{n}"] * deg, "-", color=c, label=f"r{n}-constrained")
    for k, (lim, unit) in enumerate([(tol[0], "m"), (tol[3], "deg")]):
        for sgn in (-1, 1):
            ax[1, k].axhline(sgn * lim, color="k", lw=1.2)
    ax[0, 0].set_ylabel("right-hand position [m]")
    ax[0, 1].set_ylabel("right-hand orientation (rotation vector) [deg]")
    ax[1, 0].set_ylabel("relative position error d_p - d*_p [m]")
    ax[1, 1].set_ylabel("relative orientation error d_o [deg]")
    for k, title in enumerate(["(a)", "(b)", "(c)", "(d)"]):
        axk = ax.flat[k]
        axk.set_title(title, loc="left")
        axk.grid(alpha=0.3)
        axk.legend(fontsize=6, ncol=3)
    for axk in ax[1]:
        axk.set_xlabel("time [s]")
    fig.suptitle(f"E1, {a.level} level: task leaves the band ({s_task['samples_outside_band'][a.level]} samples "
                 f"outside), constrained {s_cons['samples_outside_band'][a.level]} outside")
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)
    print(f"plot_fig5: wrote {a.out}")


if __name__ == "__main__":
    main()
