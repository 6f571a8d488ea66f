#!/usr/bin/python3
"""The maps of a sweep (docs/sweeps.md), from the sweep.json that `duet sweep collect` writes.

  plot_sweep.py DIR/sweep.json [--out FILE.png]

Two axes or more: a heat map of the worst max |error| / tolerance over the six axes of the relative
pose (the band of (21)-(22)) against the map's two axes (the sweep file's `map:`, else its first
two), at the reference and at the plant side by side; one row of maps per value of the other axes.
A cell is green below 1 (inside the band), orange to red above (a log-spaced scale); the reference's cells are marked ✓ / ✗ (inside
the band or not), the plant's with the run's verdict (pass / FAIL: the scenario's expect: lines).
One axis: a line plot of the same two figures. A run that is not complete is a grey cell "—".
Written next to sweep.json as map.png (or line.png) unless --out says otherwise.
"""
import argparse
import itertools
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

WHERE = (("reference", "worst_err_over_tol_reference"), ("plant", "worst_err_over_tol_plant"))


# the colour bins: green inside the band (< 1), orange to red outside, log-spaced
BINS = [0.0, 0.5, 0.8, 0.9, 1.0, 1.05, 1.1, 1.25, 1.5, 2.0, 5.0, 10.0, 30.0, 100.0, 1e9]


def fmt(x):
    return "%.3f" % x if x < 10 else "%.1f" % x


def ratio(row, key):
    v = row.get(key)
    return float(v) if row.get("state") == "complete" and v is not None else np.nan


def heat_panel(ax, rows, xa, ya, key, where, norm):
    xs, ys = xa["labels"], ya["labels"]
    grid = np.full((len(ys), len(xs)), np.nan)
    for r in rows:
        i, j = ys.index(r[ya["name"]]), xs.index(r[xa["name"]])
        grid[i, j] = ratio(r, key) if np.isnan(grid[i, j]) else max(grid[i, j], ratio(r, key))
        verdict = None
        if r.get("state") != "complete":
            text = "—"
        elif where == "reference":
            text = "%s %s" % (fmt(grid[i, j]), "✓" if grid[i, j] <= 1 else "✗")
        else:
            verdict = "pass" if r.get("expect_pass") else "FAIL"
            text = "%s\n%s" % (fmt(grid[i, j]), verdict)
        ax.text(j, i, text, ha="center", va="center", fontsize=8,
                fontweight="bold" if verdict == "FAIL" or "✗" in text else "normal")
    below = sum(1 for b in BINS[1:] if b <= 1.0)  # the bins inside the band: greens; outside: yellow to red
    colours = list(plt.get_cmap("Greens_r")(np.linspace(0.15, 0.55, below)))
    colours += list(plt.get_cmap("YlOrRd")(np.linspace(0.12, 0.95, len(BINS) - 1 - below)))
    cmap = mcolors.ListedColormap(colours)
    cmap.set_bad("#cccccc")
    im = ax.imshow(np.ma.masked_invalid(grid), cmap=cmap, norm=norm, origin="lower", aspect="auto")
    ax.set_xticks(range(len(xs)), xs, fontsize=8)
    ax.set_yticks(range(len(ys)), ys, fontsize=8)
    ax.set_xlabel(xa["name"])
    ax.set_ylabel(ya["name"])
    return im


def heat_maps(sweep, rows, out):
    axes = {a["name"]: a for a in sweep["axes"]}
    names = [a["name"] for a in sweep["axes"]]
    m = sweep.get("map") or {}
    xn, yn = m.get("x") or names[0], m.get("y") or names[1]
    others = [n for n in names if n not in (xn, yn)]
    facets = list(itertools.product(*[axes[n]["labels"] for n in others])) or [()]
    norm = mcolors.BoundaryNorm(BINS, len(BINS) - 1)
    fig, grid = plt.subplots(len(facets), 2, figsize=(11, 1.0 + 3.0 * len(facets)), squeeze=False,
                             layout="constrained")
    for f, facet in enumerate(facets):
        sel = [r for r in rows if all(r[n] == v for n, v in zip(others, facet))]
        title = ", ".join("%s = %s" % (n, v) for n, v in zip(others, facet))
        for c, (where, key) in enumerate(WHERE):
            ax = grid[f][c]
            im = heat_panel(ax, sel, axes[xn], axes[yn], key, where, norm)
            ax.set_title("%s%s: max |error| / tolerance" % (title + "\n" if title else "", where), fontsize=9)
    bar = fig.colorbar(im, ax=grid, shrink=0.8, label="worst over x, y, z, rx, ry, rz of max |error| / tolerance")
    bar.set_ticks(BINS[:-1], labels=["%g" % b for b in BINS[:-1]])
    fig.suptitle("%s: reference ✓ inside the band; plant: the scenario's expect: lines" % sweep["name"], fontsize=10)
    fig.savefig(out, dpi=110)


def line_plot(sweep, rows, out):
    a = sweep["axes"][0]
    fig, ax = plt.subplots(figsize=(7, 4))
    x = range(len(a["labels"]))
    for where, key in WHERE:
        y = [max([ratio(r, key) for r in rows if r[a["name"]] == lab] or [np.nan]) for lab in a["labels"]]
        ax.plot(x, y, "-", label=where)
        for xi, lab in zip(x, a["labels"]):
            for r in rows:
                if r[a["name"]] == lab and r.get("state") == "complete":
                    ok = ratio(r, key) <= 1 if where == "reference" else r.get("expect_pass")
                    ax.plot(xi, ratio(r, key), "o" if ok else "x", color="tab:green" if ok else "tab:red")
    ax.axhline(1.0, color="k", lw=0.8, ls="--")
    ax.set_xticks(list(x), a["labels"])
    ax.set_xlabel(a["name"])
    ax.set_ylabel("worst max |error| / tolerance")
    ax.set_title("%s (o: inside the band / pass, x: outside / FAIL)" % sweep["name"], fontsize=9)
    ax.legend()
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("sweep_json")
    p.add_argument("--out")
    a = p.parse_args()
    with open(a.sweep_json) as f:
        sweep = json.load(f)
    rows = sweep["rows"]
    two = len(sweep["axes"]) >= 2
    out = a.out or os.path.join(os.path.dirname(os.path.abspath(a.sweep_json)), "map.png" if two else "line.png")
    (heat_maps if two else line_plot)(sweep, rows, out)
    print(out)


if __name__ == "__main__":
    sys.exit(main())
