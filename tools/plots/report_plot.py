#!/usr/bin/python3
"""Figures of `situated report`.

usage: report_plot.py table1 out.png paper_summary.json improved_summary.json
       report_plot.py sweeps out.png "LABEL=summary.json" ["LABEL=summary.json" ...]
  Table 1 as a figure: MSPE and steps to situate against the number of samples, median with the
  min-max band over seeds for each recipe (summary.json of `situated experiment learn --seeds`),
  beside the paper's three trials. A missing summary file is left out. `sweeps` draws any
  labelled sweeps the same way (e.g. one body against another); a missing file is an error there.
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER = {49: (19.4, 0.131), 102: (9.6, 0.072), 193: (5.2, 0.009)}


def series(summary, key):
    xs, med, lo, hi = [], [], [], []
    for row in summary["table"]:
        c = row.get(key)
        if not c or c.get("n", 0) == 0:
            continue
        xs.append(row["samples"]["median"])
        med.append(c["median"])
        lo.append(c["min"])
        hi.append(c["max"])
    return xs, med, lo, hi


def draw(out, sweeps, title):
    """sweeps: (label, summary dict) in order. One legend below both panels."""
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.6 + 0.22 * len(sweeps)))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for k, (label, s) in enumerate(sweeps):
        colour = colours[k % len(colours)]
        n = s["table"][-1]["mspe"]["n"] if s["table"] else 0
        for ax, key in zip(axes, ["mspe", "avg_steps_to_situate"]):
            xs, med, lo, hi = series(s, key)
            ax.plot(xs, med, "o-", color=colour, label=f"ours, {label} (median, min-max of {n} seeds)" if ax is axes[0] else None)
            ax.fill_between(xs, lo, hi, color=colour, alpha=0.12)
        xs, med, _, _ = series(s, "mspe_mean_baseline")
        axes[0].plot(xs, med, ":", color=colour, label="predict the mean (each sweep's own runs)" if k == 0 else None)
    px = sorted(PAPER)
    axes[0].plot(px, [PAPER[x][1] for x in px], "ks--", label="paper, Table 1 (one run)")
    axes[1].plot(px, [PAPER[x][0] for x in px], "ks--")
    axes[0].set_yscale("log")
    axes[0].set_ylabel("MSPE per sensory unit (7-step lookahead)")
    axes[1].set_ylabel("steps to situate (average of the tests)")
    for ax in axes:
        ax.set_xlabel("samples in the training set")
        ax.grid(alpha=0.3)
    rows = len(sweeps) + 2
    fig.legend(loc="lower center", ncol=1 if rows > 4 else 2, fontsize=8, frameon=False)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout(rect=(0, 0.042 * rows if rows > 4 else 0.12, 1, 1))
    fig.savefig(out, dpi=110)


def table1(out, files):
    sweeps = [(label, json.load(open(path))) for label, path in zip(["paper recipe", "improved recipe"], files)
              if os.path.exists(path)]
    draw(out, sweeps, "Table 1: learning trials")


def labelled_sweeps(out, args):
    sweeps = []
    for a in args:
        label, sep, path = a.partition("=")
        if not sep or not label or not path:
            sys.exit(f"report_plot.py sweeps: '{a}' is not LABEL=summary.json")
        try:
            s = json.load(open(path))
            series(s, "mspe")
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"report_plot.py sweeps: {path}: not a summary.json of `situated experiment learn --seeds` ({e})")
        sweeps.append((label, s))
    draw(out, sweeps, "Table 1 over bodies and models")


def main():
    if len(sys.argv) == 5 and sys.argv[1] == "table1":
        table1(sys.argv[2], sys.argv[3:5])
    elif len(sys.argv) >= 4 and sys.argv[1] == "sweeps":
        labelled_sweeps(sys.argv[2], sys.argv[3:])
    else:
        sys.exit(__doc__)


if __name__ == "__main__":
    main()
