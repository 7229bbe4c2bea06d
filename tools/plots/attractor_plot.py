#!/usr/bin/python3
"""Figures of one `situated experiment attractor` run (Tani 1996, section 6, Fig. 15):
  attractor_fig15.png     Fig. 15: (a) the closed-loop orbits of two context units after the
                          transient, one colour per initial context; (b) an enlargement of the
                          box drawn in (a);
  attractor_measures.png  the measurements: between-orbit set distances against each orbit's
                          noise floor (two halves of itself), the correlation integrals with the
                          fitted range, the predicted sensory vectors against the true nodes',
                          and (same programs) the distance between the orbits over time.

usage: attractor_plot.py attractor.json out_dir
"""
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ZOOM = 0.2  # side of the enlarged box, as a share of the orbits' range


def fig15(d, path):
    units = d["settings"]["units"]
    orbits = [np.array(o["orbit"]) for o in d["orbits"]]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 5.2))
    colours = plt.cm.tab10(np.arange(len(orbits)) % 10)
    for k, (o, col) in enumerate(zip(orbits, colours)):
        a.plot(o[0], o[1], ".", ms=1.5, color=col, label=f"context {k}")
    allp = np.hstack(orbits)
    lo, hi = allp.min(axis=1), allp.max(axis=1)
    span = max(hi[0] - lo[0], hi[1] - lo[1], 1e-6)
    # The box: around the point of orbit 0 with the most neighbours within it.
    o0 = orbits[0]
    half = 0.5 * ZOOM * span
    sub = o0[:, :: max(1, o0.shape[1] // 400)]
    counts = [np.sum((np.abs(allp[0] - x) < half) & (np.abs(allp[1] - y) < half)) for x, y in sub.T]
    cx, cy = sub[:, int(np.argmax(counts))]
    cx = min(max(cx, lo[0] + half), hi[0] - half) if hi[0] - lo[0] > 2 * half else 0.5 * (lo[0] + hi[0])
    cy = min(max(cy, lo[1] + half), hi[1] - half) if hi[1] - lo[1] > 2 * half else 0.5 * (lo[1] + hi[1])
    a.add_patch(plt.Rectangle((cx - half, cy - half), 2 * half, 2 * half, fill=False, ec="k", lw=0.8))
    for k, (o, col) in enumerate(zip(orbits, colours)):
        b.plot(o[0], o[1], ".", ms=2.5, color=col)
    b.set_xlim(cx - half, cx + half)
    b.set_ylim(cy - half, cy + half)
    s = d["settings"]
    bt = d["between"]
    a.set_title(f"(a) c{units[0]}-c{units[1]}, {len(orbits)} initial contexts, {s['program']} programs,\n"
                f"steps {s['drop'] + 1}..{s['steps']}; same set: {'yes' if bt['same_invariant_set'] else 'no'} "
                f"(ratio {bt['ratio_to_floor']:.2f})", fontsize=9)
    b.set_title("(b) enlargement of the box in (a)", fontsize=9)
    for ax in (a, b):
        ax.set_xlabel(f"c{units[0]}")
        ax.set_ylabel(f"c{units[1]}")
    a.legend(fontsize=7, markerscale=5, loc="best")
    fig.suptitle(f"{d.get('workspace', '')} seed {d['seed']}: context orbits in closed loop (Fig. 15)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def measures(d, path):
    same = "synchrony" in d
    fig, axes = plt.subplots(1, 4 if same else 3, figsize=(17 if same else 13.5, 4.2))
    # Set distances
    ax = axes[0]
    floors = [o["noise_floor"] for o in d["orbits"]]
    pairs = d["between"]["pairs"]
    ax.bar(np.arange(len(floors)), floors, color="0.6", label="noise floor (halves of one orbit)")
    x0 = len(floors) + 1
    ax.bar(x0 + np.arange(len(pairs)), [p["normalised_mean_nn"] for p in pairs], color="C0",
           label="between orbits i, j")
    tol = d["settings"]["same_set_ratio"] * max(d["between"]["median_noise_floor"], d["settings"]["min_floor"])
    ax.axhline(tol, color="C3", lw=0.8, ls="--", label="same-set threshold")
    ax.set_xticks(list(range(len(floors))) + list(x0 + np.arange(len(pairs))))
    ax.set_xticklabels([str(k) for k in range(len(floors))] + [f"{p['i']}-{p['j']}" for p in pairs], fontsize=6,
                       rotation=90)
    ax.set_ylabel("mean nearest-neighbour distance / RMS radius")
    ax.set_title("set distances (context space)", fontsize=9)
    ax.legend(fontsize=7)
    # Correlation integrals
    ax = axes[1]
    for k, o in enumerate(d["orbits"]):
        c = o["correlation"]
        ax.loglog(c["r"], c["c"], ".-", lw=0.7, ms=3, label=f"{k}: D={c['dimension']:.2f}")
    pc = d["pooled"]["correlation"]
    ax.loglog(pc["r"], pc["c"], "k-", lw=1.5, label=f"pooled: D={pc['dimension']:.2f}")
    ax.set_xlabel("r (fitted range)")
    ax.set_ylabel("C(r)")
    ax.set_title(f"correlation dimension (Grassberger-Procaccia)\npooled fit r in [{pc['r_lo']:.3g}, {pc['r_hi']:.3g}]",
                 fontsize=9)
    ax.legend(fontsize=7)
    # Predicted p against the true nodes' p (address units 0 and 1)
    ax = axes[2]
    cmp = d["comparison"]
    cl = cmp["orbit_clusters"]
    if cl:
        ax.scatter([c["p"][0] for c in cl], [c["p"][1] for c in cl], s=[3000 * c["share"] for c in cl], c="C0",
                   alpha=0.5, label="orbit's predicted p (clusters, area = share)")
    nodes = d["environment"]["nodes"]
    ax.plot([n["p"][0] for n in nodes], [n["p"][1] for n in nodes], "kx", label="true nodes' p (codebook)")
    ax.set_xlabel("p unit 0")
    ax.set_ylabel("p unit 1")
    ax.set_title(f"orbit steps near a true p: {cmp['share_orbit_steps_near_true_p']:.2f}, "
                 f"true nodes visited: {cmp['share_true_nodes_visited_by_orbit']:.2f}", fontsize=9)
    ax.legend(fontsize=7)
    if same:
        ax = axes[3]
        s = d["synchrony"]["series"]
        ax.semilogy([e["step"] for e in s], [max(e["max_distance"], 1e-6) for e in s], "C0-")
        ax.axhline(d["synchrony"]["tolerance"], color="C3", ls="--", lw=0.8)
        ax.set_xlabel("step")
        ax.set_ylabel("max |c_k(n) - c_0(n)|")
        ax.set_title(f"same program: converged at step {d['synchrony']['converged_at_step']}", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    with open(sys.argv[1]) as f:
        d = json.load(f)
    out = sys.argv[2]
    fig15(d, os.path.join(out, "attractor_fig15.png"))
    measures(d, os.path.join(out, "attractor_measures.png"))


if __name__ == "__main__":
    main()
