#!/usr/bin/python3
"""Fig. 11 of the paper from `situated experiment plan`: every distinct motor program the
planner found for one goal, walked through the workspace's true graph from the start node and
drawn along the robot's true paths, coloured by its verdict (optimal: reaches the goal by the
shortest route; redundant: reaches it by a longer one; wrong goal: ends elsewhere). The chosen
program is drawn thicker.

usage: fig11_plot.py fig11.json out.png
  fig11.json: {"map": occupancy grid JSON, "workspace", "goal_id", "start": [x, y], "goal": [x, y],
               "programs": [{"program", "verdict", "chosen", "cost", "distance_m", "path": [[x, y], ...]}]}
"""
import json
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from occupancy import draw_map  # noqa: E402

COLOURS = {"optimal": "tab:green", "redundant": "tab:orange", "wrong goal": "tab:red"}


def main():
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    d = json.load(open(sys.argv[1]))
    progs = d["programs"]
    n = len(progs)
    cols = min(4, n)
    rows = (n + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(3.6 * cols, 3.6 * rows), squeeze=False)
    for k, ax in enumerate(axes.flat):
        if k >= n:
            ax.axis("off")
            continue
        p = progs[k]
        draw_map(ax, d["map"])
        if p["path"]:
            xs, ys = zip(*p["path"])
            ax.plot(xs, ys, color=COLOURS.get(p["verdict"], "k"), lw=3.0 if p["chosen"] else 1.6)
        ax.plot(*d["start"], "o", color="tab:blue", ms=8)
        ax.plot(*d["goal"], "*", color="gold", ms=14, mec="k")
        ax.set_title("%s%s\n%s, E %.3f, %.1f m" % (p["program"], " (chosen)" if p["chosen"] else "", p["verdict"],
                                                  p["cost"], p["distance_m"]), fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
    fig.suptitle("Fig. 11: programs found for goal %s on %s (start: blue dot, goal: star)" % (d["goal_id"], d["workspace"]),
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(sys.argv[2], dpi=90)


if __name__ == "__main__":
    main()
