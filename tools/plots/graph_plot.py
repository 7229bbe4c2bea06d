#!/usr/bin/python3
"""The ground-truth graph of a workspace (situated map graph) over its map: nodes at the mean
pose of their events (arrow: arrival heading; circle: branch, square: terminal), edges along
the robot's true path of one trial (blue: decision 0, orange: decision 1, red: terminal), with
the edge's agreement where it is below 1.

usage: graph_plot.py data.json graph.json out.png
  data.json: {"map": occupancy grid JSON as `situated map show` writes it}
"""
import json
import math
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
    g = json.load(open(sys.argv[2]))
    nodes = {n["id"]: n for n in g["nodes"]}
    fig, ax = plt.subplots(figsize=(10, 9))
    extent = draw_map(ax, data["map"])
    colours = {0: "tab:blue", 1: "tab:orange"}
    for e in g["edges"]:
        src = nodes[e["from"]]
        col = "tab:red" if src["kind"] == "terminal" else colours[e["decision"]]
        path = np.array(e["path"]) if e.get("path") else np.array([[src["x"], src["y"]], [nodes[e["to"]]["x"], nodes[e["to"]]["y"]]])
        # Offset the two decisions sideways a little so that shared stretches stay readable.
        off = (0.03 if e["decision"] else -0.03) if src["kind"] == "branch" else 0.0
        ax.plot(path[:, 0] + off, path[:, 1] + off, "-", color=col, lw=1.0, alpha=0.55)
        if len(path) >= 2:
            a, b = path[-2], path[-1]
            ax.annotate("", xy=(b[0] + off, b[1] + off), xytext=(a[0] + off, a[1] + off),
                        arrowprops=dict(arrowstyle="->", color=col, lw=1.0, alpha=0.8))
        if e.get("agreement", 1.0) < 0.999 and len(path) >= 2:
            mid = path[len(path) // 2]
            ax.text(mid[0] + off, mid[1] + off, f"{e['agreement']:.2f}", fontsize=6, color=col)
    for n in g["nodes"]:
        term = n["kind"] == "terminal"
        ax.plot(n["x"], n["y"], "s" if term else "o", ms=7, mfc="tab:red" if term else "tab:green", mec="k", zorder=4)
        dx, dy = 0.25 * math.cos(n["heading"]), 0.25 * math.sin(n["heading"])
        ax.annotate("", xy=(n["x"] + dx, n["y"] + dy), xytext=(n["x"], n["y"]),
                    arrowprops=dict(arrowstyle="-|>", color="k", lw=1.2), zorder=5)
        ax.text(n["x"] - 0.6 * dx + 0.05, n["y"] - 0.6 * dy + 0.05, str(n["id"]), fontsize=8, weight="bold", zorder=6)
    xs = [n["x"] for n in g["nodes"]] or [extent[0], extent[1]]
    ys = [n["y"] for n in g["nodes"]] or [extent[2], extent[3]]
    pad = 1.0
    ax.set_xlim(max(extent[0], min(xs) - pad), min(extent[1], max(xs) + pad))
    ax.set_ylim(max(extent[2], min(ys) - pad), min(extent[3], max(ys) + pad))
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    s = g.get("stats", {})
    ax.set_title(f"{g['workspace']}: {s.get('nodes', len(g['nodes']))} nodes ({s.get('branch_nodes', '?')} branch, "
                 f"{s.get('terminal_nodes', '?')} terminal), {len(g['edges'])} edges, "
                 f"agreement {s.get('agreement', float('nan')):.3f}\n"
                 "blue x=0, orange x=1, red terminal; arrow at a node: arrival heading", fontsize=9)
    fig.tight_layout()
    fig.savefig(sys.argv[3], dpi=110)


if __name__ == "__main__":
    main()
