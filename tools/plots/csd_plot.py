#!/usr/bin/python3
"""Figures of one `situated experiment csd` run (Tani 1996, sections 5.2-5.3):
  csd_fig10.png   Fig. 10: one CSD run, the cost history (E, E_g, E_c at the chosen tau) above,
                  the temporal motor program x_0..x_14 over the iterations below (grey level =
                  activation, units past the valid length tau dimmed), the stable-phase samples
                  marked with their binary programs;
  fig12_d2.png    Fig. 12: distinct programs among the stable-phase samples against d2;
  fig13_hist.png  Fig. 13: for d2 = 2.2, 3.8, 5.0 the cost of the sampled programs (left) and how
                  often each distinct program was repeated (right).

usage: csd_plot.py csd.json out_dir
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fig10(d, path):
    f = d["fig10"]
    rec = f["record"]
    it = np.array(rec["iteration"])
    tau = np.array(rec["tau"])
    x = np.array(rec["x"])  # tau_max x records
    opt = d["optimum"]
    fig, (a1, a2) = plt.subplots(2, 1, figsize=(11, 7), sharex=True,
                                 gridspec_kw={"height_ratios": [1.1, 1]})
    floor = 1e-6
    a1.semilogy(it, np.maximum(rec["E"], floor), color="black", lw=0.8, label="E (eps E_g + gamma E_c + mu E_m)")
    a1.semilogy(it, np.maximum(rec["E_g"], floor), color="tab:blue", lw=0.8, label="E_g (goal)")
    a1.semilogy(it, np.maximum(rec["E_c"], floor), color="tab:orange", lw=0.8, label="E_c (distance)")
    a1.axhline(max(opt["cost"], floor), color="tab:green", ls="--", lw=1,
               label=f"exhaustive optimum {opt['program']} (E = {opt['cost']:.4f})")
    for s in f["samples"]:
        a1.axvline(s["iteration"], color="grey", lw=0.5, ls=":")
        a1.annotate(f"{s['program']}\n{s['cost']:.3f}", (s["iteration"], 1.0), xycoords=("data", "axes fraction"),
                    xytext=(2, -4), textcoords="offset points", va="top", fontsize=7, color="tab:red")
    a1.set_ylabel("cost (continuous x)")
    a1.legend(fontsize=7, loc="lower left")
    p = d["problem"]
    a1.set_title(f"Fig. 10: CSD, {f['iterations']} iterations, d2 = {f['d2']}; start seq {p['start_seq']}, goal seq "
                 f"{p['goal_seq']} ({p['lead']} events on, robot took {p['robot_program']}); "
                 f"{len(f['programs'])} distinct programs sampled", fontsize=9)
    # Raster: units past tau dimmed (the paper shows only the valid length).
    img = np.clip(x, 0.0, 1.0)
    rgb = np.repeat((1.0 - img)[:, :, None], 3, axis=2)
    rows = np.arange(x.shape[0])[:, None]
    past = rows >= tau[None, :]
    rgb[past] = 0.75 + 0.25 * rgb[past]
    a2.imshow(rgb, aspect="auto", interpolation="nearest", origin="upper",
              extent=(it[0] - 0.5, it[-1] + 0.5, x.shape[0] - 0.5, -0.5))
    a2.step(it, tau - 0.5, where="mid", color="tab:red", lw=0.8, label="valid length tau")
    for s in f["samples"]:
        a2.axvline(s["iteration"], color="tab:red", lw=0.5, ls=":")
    a2.set_yticks(range(x.shape[0]))
    a2.set_yticklabels([f"x{n}" for n in range(x.shape[0])], fontsize=6)
    a2.set_ylabel("motor unit x_n\n(black = 1: transit; faded past tau)")
    a2.set_xlabel("iteration")
    a2.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig12(d, path):
    runs = d["d2_study"]["runs"]
    d2 = [r["d2"] for r in runs]
    n = [r["distinct"] for r in runs]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(d2, n, "o-", color="black")
    for r in runs:
        if r["found_optimum"]:
            ax.plot(r["d2"], r["distinct"], "o", mfc="none", mec="tab:green", ms=11)
    ax.set_xlabel("d2 (quadratic damping)")
    ax.set_ylabel(f"distinct programs of {runs[0]['samples']} samples")
    ax.set_xticks(d2)
    ax.set_ylim(0, max(n) * 1.1 + 1)
    ax.grid(alpha=0.3)
    ax.set_title(f"Fig. 12: diversity against d2 ({d['d2_study']['iterations_per_d2']} iterations each, "
                 f"{d['d2_study']['seconds']:.1f} s)\ngreen ring: the best sample is the exhaustive optimum", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def fig13(d, path):
    runs = d["d2_study"]["runs"]
    pick = []
    for want in (2.2, 3.8, 5.0):
        pick.append(min(runs, key=lambda r: abs(r["d2"] - want)))
    opt = d["optimum"]["cost"]
    # Costs span decades (a near-optimal cluster and a few far programs): log-spaced bins.
    costs_all = [max(p["cost"], 1e-6) for r in pick for p in r["programs"]] + [max(opt, 1e-6)]
    bins = np.geomspace(min(costs_all) * 0.9, max(costs_all) * 1.1, 31)
    maxcount = max(p["count"] for r in pick for p in r["programs"])
    cbins = np.linspace(0.5, maxcount + 0.5, min(maxcount, 25) + 1)
    fig, axes = plt.subplots(3, 2, figsize=(10, 8))
    for row, (r, label) in enumerate(zip(pick, "abc")):
        sample_costs = [r["programs"][i]["cost"] for i in r["sequence"]]
        a = axes[row][0]
        a.hist(np.maximum(sample_costs, 1e-6), bins=bins, color="tab:blue", edgecolor="white")
        a.set_xscale("log")
        a.axvline(opt, color="tab:green", ls="--", lw=1, label=f"optimum {opt:.3f}")
        a.set_ylabel(f"({label}) d2 = {r['d2']:.1f}\nsamples")
        a.legend(fontsize=7)
        b = axes[row][1]
        b.hist([p["count"] for p in r["programs"]], bins=cbins, color="tab:orange", edgecolor="white")
        b.set_ylabel("distinct programs")
        b.set_title(f"{r['distinct']} distinct of {r['samples']}; best {r['best']} ({r['best_cost']:.3f})", fontsize=8)
    axes[0][0].set_title("cost of the sampled programs", fontsize=9)
    axes[2][0].set_xlabel("cost E of the binary program (log scale)")
    axes[2][1].set_xlabel("repeat count of a program")
    fig.suptitle("Fig. 13: cost frequency (left) and repeated occurrences (right)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    with open(sys.argv[1]) as f:
        d = json.load(f)
    out = sys.argv[2]
    os.makedirs(out, exist_ok=True)
    fig10(d, os.path.join(out, "csd_fig10.png"))
    fig12(d, os.path.join(out, "fig12_d2.png"))
    fig13(d, os.path.join(out, "fig13_hist.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
