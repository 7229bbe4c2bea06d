#!/usr/bin/env python3
"""Planning success by kind of goal: goals whose image no other node's is within 0.15 in every unit
("distinct") and goals that look like another node ("lookalike").

    /usr/bin/python3 tools/analysis/goal_kinds.py GRAPH.json RUN [RUN ...]

GRAPH.json: `situated map graph` of the runs' workspace and body; RUN: a directory of
`situated experiment plan` (planning.json + sequence.json) or a sweep of seed-*/ of them. Each
node's image is the mean input of the run's events located at it (the whole travel; the
experiment judged against the images at the time of each goal, so a few goals may change kind).
"""
import argparse
import glob
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from graph_locate import locate, sequence_events  # noqa: E402

THRESHOLD = 0.15  # the situator's per-unit threshold, experiment plan's --goal-distinct


def images(sequence, graph):
    posed = [e for e in sequence if e.get("pose")]
    nodes = locate(sequence_events(posed), graph)
    sums = {}
    for n, e in zip(nodes, posed):
        if n is not None:
            sums.setdefault(n, []).append(e["p"])
    return {n: [sum(c) / len(v) for c in zip(*v)] for n, v in sums.items()}


def kinds(run_dir, graph):
    plan = json.load(open(os.path.join(run_dir, "planning.json")))
    img = images(json.load(open(os.path.join(run_dir, "sequence.json")))["sequence"], graph)

    def alike(a, b):
        return a in img and b in img and max(abs(x - y) for x, y in zip(img[a], img[b])) <= THRESHOLD

    out = {"distinct": [0, 0], "lookalike": [0, 0]}
    for r in plan["pairs"]:
        g = r["goal_node"]
        k = "lookalike" if any(alike(g, c) for c in img if c != g) else "distinct"
        out[k][0] += 1
        out[k][1] += 1 if r["success"] else 0
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("graph")
    ap.add_argument("runs", nargs="+")
    a = ap.parse_args()
    graph = json.load(open(a.graph))
    for run in a.runs:
        dirs = sorted(glob.glob(os.path.join(run, "seed-*"))) or [run]
        total = {"distinct": [0, 0], "lookalike": [0, 0]}
        for d in dirs:
            if not os.path.exists(os.path.join(d, "planning.json")):
                continue
            for k, (n, s) in kinds(d, graph).items():
                total[k][0] += n
                total[k][1] += s
        cells = ", ".join(f"{k} goals {s}/{n} reached" + (f" ({s / n:.2f})" if n else "") for k, (n, s) in total.items())
        print(f"{run}: {cells}")


if __name__ == "__main__":
    main()
