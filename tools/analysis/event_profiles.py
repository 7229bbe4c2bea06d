#!/usr/bin/env python3
"""How much the range profile of one place varies between visits, against how far apart places are.

Reads a wander.json of `situated experiment wander` (each event with its true pose and the profile
it was detected on) and a graph.json of `situated map graph` for the same robot; each event is
located at the nearest node within the graph's own gates (radius, heading). Per node: visits,
the spread of the true pose (m, rad) and of the profile (RMS over beams, m), the beams that vary
most, and the RMS distance of the node's mean profile to the nearest other node's. The last line
is the ratio of the within-node spread (norm) to the median nearest-other distance (norm): the
Kohonen map cannot separate places better than this.

Usage: /usr/bin/python3 tools/analysis/event_profiles.py wander.json graph.json
"""
import argparse
import collections
import json
import math
import sys

import numpy as np


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("wander")
    ap.add_argument("graph")
    a = ap.parse_args()
    try:
        w, g = json.load(open(a.wander)), json.load(open(a.graph))
        nodes = [(n["id"], n["x"], n["y"], n["heading"]) for n in g["nodes"]]
        radius, heading = g["locate"]["radius_m"], g["locate"]["heading_rad"]
        events = w["event_list"]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"event_profiles: {a.wander} / {a.graph}: {e}")
    if not events or "profile" not in events[0] or "yaw" not in events[0]:
        sys.exit(f"event_profiles: {a.wander}: events carry no profile/yaw (made by an older situated?)")
    by, pose = collections.defaultdict(list), collections.defaultdict(list)
    for e in events:
        best = None
        for i, x, y, h in nodes:
            d = math.hypot(e["x"] - x, e["y"] - y)
            dh = abs((e["yaw"] - h + math.pi) % (2 * math.pi) - math.pi)
            if d < radius and dh < heading and (best is None or d < best[1]):
                best = (i, d)
        if best:
            by[best[0]].append(np.array(e["profile"], dtype=float))
            pose[best[0]].append((e["x"], e["y"], e["yaw"]))
    if len(by) < 2:
        sys.exit("event_profiles: fewer than two nodes visited")
    mean = {n: np.mean(v, axis=0) for n, v in by.items()}
    print("| node | visits | pose spread (m) | heading spread (rad) | profile spread (RMS, m) | most varying beams | nearest other node (RMS, m) |")
    print("|---|---|---|---|---|---|---|")
    within, count, nearest = 0.0, 0, []
    for n in sorted(by):
        v, p = np.array(by[n]), np.array(pose[n])
        sd = v.std(axis=0)
        near = min(np.sqrt(np.mean((mean[n] - mean[m]) ** 2)) for m in mean if m != n)
        nearest.append(min(np.linalg.norm(mean[n] - mean[m]) for m in mean if m != n))
        within += float(np.sum((v - mean[n]) ** 2))
        count += len(v)
        top = ", ".join(f"{i} ({sd[i]:.2f})" for i in np.argsort(-sd)[:3] if sd[i] > 0.05) or "-"
        print(f"| {n} | {len(v)} | {math.hypot(p[:, 0].std(), p[:, 1].std()):.3f} | {math.sqrt(max(0.0, -2 * math.log(max(1e-12, abs(np.mean(np.exp(1j * p[:, 2]))))))):.3f} | "
              f"{np.sqrt(np.mean((v - mean[n]) ** 2)):.3f} | {top} | {near:.3f} |")
    w_norm, n_norm = math.sqrt(within / count), float(np.median(nearest))
    print(f"\nwithin-node spread {w_norm:.3f} m (norm), median nearest-other distance {n_norm:.3f} m: ratio {w_norm / n_norm:.2f}")


if __name__ == "__main__":
    main()
