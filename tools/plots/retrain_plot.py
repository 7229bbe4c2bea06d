#!/usr/bin/python3
"""Figure of `situated experiment retrain`: for each dataset size, left the mean square
prediction error at each lookahead step (mean over every situated test travel of every recorded
sequence, with the 25-75% band), right the distribution of the per-travel MSPE (the paper's
0.009 marked). One or more retrain.json files can be compared (one line style each).

usage: retrain_plot.py out.png retrain.json [LABEL=retrain.json ...]
"""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PAPER_MSPE = 0.009  # Table 1, third trial


def travels(result, k):
    return [t for r in result["runs"] for t in r["trials"][k]["test_travels"] if t["situated"] and "step_mse" in t]


def quantile(v, q):
    v = sorted(v)
    if not v:
        return float("nan")
    pos = q * (len(v) - 1)
    i = int(pos)
    f = pos - i
    return v[i] * (1 - f) + v[i + 1] * f if i + 1 < len(v) else v[i]


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out = sys.argv[1]
    inputs = []
    for arg in sys.argv[2:]:
        label, _, path = arg.rpartition("=")
        inputs.append((label or path, json.load(open(path))))
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(11, 4.2))
    styles = ["-", "--", ":", "-."]
    for i, (label, res) in enumerate(inputs):
        sizes = [t["samples"] for t in res["runs"][0]["trials"]]
        for k, n in enumerate(sizes):
            ts = travels(res, k)
            if not ts:
                continue
            steps = len(ts[0]["step_mse"])
            xs = list(range(1, steps + 1))
            cols = [[t["step_mse"][j] for t in ts] for j in range(steps)]
            mean = [sum(c) / len(c) for c in cols]
            name = "%s, %d samples" % (label, n) if len(inputs) > 1 else "%d samples" % n
            line, = ax1.plot(xs, mean, styles[i % len(styles)], marker="o", ms=3, label=name)
            ax1.fill_between(xs, [quantile(c, 0.25) for c in cols], [quantile(c, 0.75) for c in cols],
                             color=line.get_color(), alpha=0.12, lw=0)
            ax2.hist([min(t["mspe"], 0.2499) for t in ts], bins=[j * 0.01 for j in range(0, 26)], histtype="step",
                     color=line.get_color(), linestyle=styles[i % len(styles)], label=name)
    ax1.set_xlabel("lookahead step")
    ax1.set_ylabel("mean square error per unit")
    ax1.set_title("lookahead error by step (mean, 25-75% band)", fontsize=10)
    ax1.legend(fontsize=7)
    ax2.axvline(PAPER_MSPE, color="k", lw=1, ls="--")
    ax2.text(PAPER_MSPE, ax2.get_ylim()[1] * 0.95, " paper 0.009", fontsize=7, va="top")
    ax2.set_xlabel("MSPE of one test travel (0.25 and above in the last bin)")
    ax2.set_ylabel("test travels")
    ax2.set_title("per-travel MSPE", fontsize=10)
    ax2.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out, dpi=110)


if __name__ == "__main__":
    main()
