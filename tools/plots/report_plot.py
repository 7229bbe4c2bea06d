#!/usr/bin/python3
"""Figures of `situated report`.

usage: report_plot.py table1 out.png paper_summary.json improved_summary.json
  Table 1 as a figure: MSPE and steps to situate against the number of samples, median with the
  min-max band over seeds for each recipe (summary.json of `situated experiment learn --seeds`),
  beside the paper's three trials. A missing summary file is left out.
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


def table1(out, files):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    colours = {"paper recipe": "tab:blue", "improved recipe": "tab:green"}
    for label, path in zip(colours, files):
        if not os.path.exists(path):
            continue
        s = json.load(open(path))
        n = s["table"][-1]["mspe"]["n"] if s["table"] else 0
        for ax, key in zip(axes, ["mspe", "avg_steps_to_situate"]):
            xs, med, lo, hi = series(s, key)
            ax.plot(xs, med, "o-", color=colours[label], label=f"ours, {label} (median, min-max of {n} seeds)")
            ax.fill_between(xs, lo, hi, color=colours[label], alpha=0.15)
        xs, med, _, _ = series(s, "mspe_mean_baseline")
        axes[0].plot(xs, med, ":", color=colours[label], label=f"predict the mean ({label} runs)")
    px = sorted(PAPER)
    axes[0].plot(px, [PAPER[x][1] for x in px], "ks--", label="paper, Table 1 (one run)")
    axes[1].plot(px, [PAPER[x][0] for x in px], "ks--", label="paper, Table 1 (one run)")
    axes[0].set_yscale("log")
    axes[0].set_ylabel("MSPE per sensory unit (7-step lookahead)")
    axes[1].set_ylabel("steps to situate (average of the tests)")
    for ax in axes:
        ax.set_xlabel("samples in the training set")
        ax.grid(alpha=0.3)
    axes[0].legend(fontsize=7)
    axes[1].legend(fontsize=7)
    fig.suptitle("Table 1: learning trials", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


def main():
    if len(sys.argv) < 3 or sys.argv[1] != "table1" or len(sys.argv) != 5:
        sys.exit(__doc__)
    table1(sys.argv[2], sys.argv[3:5])


if __name__ == "__main__":
    main()
