#!/usr/bin/python3
"""Figures of one `situated experiment learn` run:
  fig6_error_histogram.png  Fig. 6: distribution of the lookahead prediction error of every
                            sensory unit in the final trial (fraction below 0.1 marked);
  fig7b_lookahead.png       Fig. 7 b: one test travel of the final trial, the actual sensory
                            sequence beside the lookahead, the motor program and the context;
  trials.png                MSPE and steps to situate per trial, beside the baselines and the
                            paper's Table 1.

usage: learn_plot.py learning.json out_dir
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

PAPER = {49: (19.4, 0.131), 102: (9.6, 0.072), 193: (5.2, 0.009)}
UNITS = ["addr 1", "addr 2", "addr 3", "distance", "terminal"]


def fig6(trial, path):
    errs = []
    for t in trial["test_travels"]:
        if t.get("situated"):
            errs.extend(np.abs(np.array(t["predicted"]) - np.array(t["actual"])).ravel())
    fig, ax = plt.subplots(figsize=(6, 4))
    if errs:
        errs = np.array(errs)
        ax.hist(errs, bins=np.arange(0, 1.0001, 0.05), color="tab:blue", edgecolor="white")
        good = float(np.mean(errs < 0.1))
        ax.axvline(0.1, color="tab:red", ls="--")
        ax.set_title(f"Fig. 6: lookahead error, trial {trial['trial']} ({trial['samples']} samples)\n"
                     f"{100 * good:.0f}% of {len(errs)} unit predictions below 0.1 (paper: > 70%)", fontsize=10)
    else:
        ax.set_title("no situated test travel")
    ax.set_xlabel("|p-hat - p| per sensory unit")
    ax.set_ylabel("count")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def bars(ax, rows, title, labels):
    rows = np.array(rows)
    n, u = rows.shape
    w = 0.8 / u
    for j in range(u):
        ax.bar(np.arange(n) + j * w, rows[:, j], width=w, label=labels[j] if labels else None)
    ax.set_xticks(np.arange(n) + 0.4 - w / 2)
    ax.set_xticklabels([str(i) for i in range(n)])
    ax.set_ylim(0, 1)
    ax.set_title(title, fontsize=9)


def fig7b(trial, path):
    tests = [t for t in trial["test_travels"] if t.get("situated")]
    if not tests:
        return
    # the median test, so the figure is typical rather than the best
    t = sorted(tests, key=lambda t: t["mspe"])[len(tests) // 2]
    actual = [t["p0"]] + t["actual"]
    look = [t["p0"]] + t["predicted"]
    ctx = [t["context0"]] + t["contexts"]
    fig, axes = plt.subplots(1, 4, figsize=(15, 3.8), gridspec_kw={"width_ratios": [3, 3, 1.2, 3]})
    bars(axes[0], actual, "actual sensory input p_n (step 0 = situated point)", UNITS)
    bars(axes[1], look, f"lookahead p-hat_n (MSPE {t['mspe']:.4f})", UNITS)
    axes[2].bar(np.arange(len(t["program"])), t["program"], color="k")
    axes[2].set_ylim(0, 1.2)
    axes[2].set_title("motor program x_n\n" + "".join(str(x) for x in t["program"]), fontsize=9)
    bars(axes[3], ctx, "context c_n (lookahead)", [f"c{i}" for i in range(len(ctx[0]))])
    axes[0].legend(fontsize=7, loc="upper right")
    axes[3].legend(fontsize=7, loc="upper right")
    for ax in axes:
        ax.set_xlabel("step")
    fig.suptitle(f"Fig. 7 b: test travel {t['episode']} of trial {trial['trial']}, situated after {t['steps']} steps",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def trials_fig(run, path):
    tr = run["trials"]
    n = [t["samples"] for t in tr]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4))
    a.plot(n, [t["mspe"] for t in tr], "o-", label="RNN lookahead")
    a.plot(n, [t["mspe_mean_baseline"] for t in tr], "s--", label="predict the mean")
    a.plot(n, [t["mspe_memoryless"] for t in tr], "^--", label="memoryless")
    pn = [k for k in PAPER]
    a.plot(pn, [PAPER[k][1] for k in pn], "kx:", label="paper (Table 1)")
    a.set_xlabel("samples")
    a.set_ylabel("MSPE per sensory unit")
    a.set_yscale("log")
    a.legend(fontsize=8)
    b.plot(n, [t["avg_steps_to_situate"] for t in tr], "o-", label="RNN")
    b.plot(n, [t["avg_steps_memoryless"] for t in tr], "^--", label="memoryless")
    b.plot(pn, [PAPER[k][0] for k in pn], "kx:", label="paper (Table 1)")
    b.set_xlabel("samples")
    b.set_ylabel("steps to situate")
    b.legend(fontsize=8)
    fig.suptitle(f"{run.get('workspace', '')} seed {run['seed']}, {run['options']['train_mode']}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    run = json.load(open(sys.argv[1]))
    out = sys.argv[2]
    final = run["trials"][-1]
    fig6(final, os.path.join(out, "fig6_error_histogram.png"))
    fig7b(final, os.path.join(out, "fig7b_lookahead.png"))
    trials_fig(run, os.path.join(out, "trials.png"))


if __name__ == "__main__":
    main()
