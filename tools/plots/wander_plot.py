#!/usr/bin/python3
"""Fig. 3 of the paper for one wander run: (a) the trajectory over the map with branch and
terminal points marked, (b) the sensory flow (range profile per scan; darker = farther).

usage: wander_plot.py trajectory_data.json wander.json out.png
"""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from occupancy import draw_map  # noqa: E402


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    data = json.load(open(sys.argv[1]))
    run = json.load(open(sys.argv[2]))
    traj = np.array(data["trajectory"]) if data["trajectory"] else np.zeros((0, 3))
    fig, (ax, axf) = plt.subplots(1, 2, figsize=(13, 6.5), gridspec_kw={"width_ratios": [1.3, 1]})
    draw_map(ax, data["map"])
    if len(traj):
        ax.plot(traj[:, 1], traj[:, 2], "-", color="tab:blue", lw=0.8, alpha=0.8, label="trajectory")
        ax.plot(traj[0, 1], traj[0, 2], "go", ms=8, label="start")
        pad = 1.0
        ax.set_xlim(traj[:, 1].min() - pad, traj[:, 1].max() + pad)
        ax.set_ylim(traj[:, 2].min() - pad, traj[:, 2].max() + pad)
    evs = run.get("event_list", [])
    b = [e for e in evs if e["kind"] == "branch" and e["x"] is not None]
    t = [e for e in evs if e["kind"] == "terminal" and e["x"] is not None]
    if b:
        ax.scatter([e["x"] for e in b], [e["y"] for e in b], s=28, c=["tab:orange" if e["decision"] else "tab:purple" for e in b],
                   zorder=3, label="branch (orange x=1, purple x=0)")
    if t:
        ax.scatter([e["x"] for e in t], [e["y"] for e in t], s=60, marker="X", c="tab:red", zorder=3, label="terminal")
    for e in evs[:12]:
        if e["x"] is not None:
            ax.annotate(str(e["seq"]), (e["x"], e["y"]), textcoords="offset points", xytext=(4, 4), fontsize=7)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(f"(a) {run['workspace']}: {run['events']} events, {run['collisions']} collisions, seed {run['seed']}")
    ax.legend(loc="upper right", fontsize=7)

    flow = data.get("flow", [])
    if flow:
        # Show at most ~600 scans so that the branch structure stays visible.
        n = min(len(flow), 600)
        prof = np.array([f["profile"] for f in flow[:n]])
        ts = np.array([f["t"] for f in flow[:n]])
        axf.imshow(prof, cmap="gray_r", aspect="auto", origin="lower", interpolation="nearest",
                   extent=[-80, 80, ts[0], ts[-1]], vmin=0, vmax=5)
        for e in evs:
            if e["stamp"] <= ts[-1]:
                axf.axhline(e["stamp"], color="tab:red" if e["kind"] == "terminal" else "tab:orange", lw=0.6)
        axf.set_xlabel("beam direction [deg] (right ... left)")
        axf.set_ylabel("time [s]")
        axf.set_title(f"(b) sensory flow, first {n} scans (darker = farther)")
    fig.tight_layout()
    fig.savefig(sys.argv[3], dpi=110)


if __name__ == "__main__":
    main()
