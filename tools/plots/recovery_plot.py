#!/usr/bin/python3
"""Fig. 8 b of the paper from `situated experiment recovery`: for one disturbance (the first in
which situatedness was lost), the actual sensory input against the situator's one-step
prediction per branch step, unit by unit, with the steps at which the obstacle was put down and
taken away, the step from which the prediction was correct again and the steps the robot was
situated; below it, per disturbance, the events from the removal to the prediction correct
again and to situated again.

usage: recovery_plot.py recovery.json out.png
"""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

UNITS = ["lattice 1", "lattice 2", "lattice 3", "distance", "terminal"]


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    r = json.load(open(sys.argv[1]))
    ds = r["disturbances"]
    if not ds:
        sys.exit("recovery_plot: no disturbances in " + sys.argv[1])
    ds = [d for d in ds if d.get("placed", True)]
    if not ds:
        sys.exit("recovery_plot: no obstacle was placed in " + sys.argv[1])
    pick = next((d for d in ds if d["lost"]), ds[0])
    steps = pick["steps"]
    seqs = [s["seq"] for s in steps]
    n_units = len(steps[0]["p"]) if steps else 0
    fig, axes = plt.subplots(n_units + 1, 1, figsize=(9, 1.6 * (n_units + 1) + 1.2), sharex=False)
    for u in range(n_units):
        ax = axes[u]
        ax.plot(seqs, [s["p"][u] for s in steps], "o-", color="k", ms=3, lw=1, label="actual")
        ax.plot(seqs, [s["predicted"][u] for s in steps], "s--", color="tab:red", ms=3, lw=1, label="predicted")
        ax.axvline(pick["placed_after"] + 0.5, color="tab:orange", lw=1)
        ax.axvline(pick["removed_at"], color="tab:green", lw=1)
        if pick.get("correct_again_at") is not None:
            ax.axvline(pick["correct_again_at"] - 0.5, color="tab:purple", lw=1, ls=":")
        for s in steps:
            if s["situated"]:
                ax.axvspan(s["seq"] - 0.5, s["seq"] + 0.5, color="tab:blue", alpha=0.08, lw=0)
        ax.set_ylim(-0.05, 1.05)
        ax.set_ylabel(UNITS[u] if u < len(UNITS) else "p%d" % u, fontsize=8)
        if u == 0:
            ax.legend(fontsize=7, loc="upper right")
            ax.set_title("Fig. 8 b: %s seed %s, disturbance %d (orange: obstacle down, green: removed, "
                         "purple: correct again, blue: situated)"
                         % (r["workspace"], r["seed"], pick["disturbance"]), fontsize=9)
    ax = axes[-1]
    ks = [d["disturbance"] for d in ds]
    vals = [d.get("steps_to_recover_after_removal", None) for d in ds]
    correct = [d.get("steps_to_correct_after_removal", None) for d in ds]
    ax.bar([k - 0.2 for k in ks], [v if v is not None else 0 for v in correct], width=0.4, color="tab:purple",
           label="prediction correct again")
    ax.bar([k + 0.2 for k in ks], [v if v is not None else 0 for v in vals], width=0.4,
           color=["tab:blue" if v is not None else ("tab:gray" if not d["lost"] else "tab:red") for v, d in zip(vals, ds)],
           label="situated again")
    ax.legend(fontsize=7, loc="upper right")
    ax.set_xticks(ks)
    ax.set_xlabel("disturbance (grey: never lost; red: not recovered)", fontsize=8)
    ax.set_ylabel("events after\nremoval", fontsize=8)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=90)


if __name__ == "__main__":
    main()
