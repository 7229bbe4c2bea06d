#!/usr/bin/env python3
"""How much the range profile of one place varies between visits, against how far apart places are.

Reads a wander.json of `situated experiment wander` (each event with its true pose and the profile
it was detected on) and a graph.json of `situated map graph` for the same robot; each event is
located at the nearest node within the graph's own gates (radius, heading). Per node: visits,
the spread of the true pose (m, rad) and of the profile (RMS over beams, m), the beams that vary
most, and the RMS distance of the node's mean profile to the nearest other node's. The last line
is the ratio of the within-node spread (norm) to the median nearest-other distance (norm): the
Kohonen map cannot separate places better than this.

How well the profile alone could tell the places apart, given the true nodes: nodes whose mean
profiles are closer than --alias RMS are merged (the models must tell those apart by history),
the class means are taken over the first --samples events, and each later event is given the
nearest class mean, with the Euclidean and with the Manhattan distance.

Then the same travel with perfect perception: a count model of the true graph from the first
--samples events ((node, decision) -> most frequent next node) predicts each later event's node
(one-step accuracy, and the share of (node, decision) pairs never seen) and whole --lookahead-step
routes from the true node under the decisions taken, travels one after another (the part of
Table 1's lookahead that the data, not the perception, decide).

Usage: /usr/bin/python3 tools/analysis/event_profiles.py wander.json graph.json [--samples 193] [--lookahead 7]
       [--alias 0.1]
"""
import argparse
import collections
import json
import math
import sys

import numpy as np

from graph_locate import locate


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("wander")
    ap.add_argument("graph")
    ap.add_argument("--samples", type=int, default=193)
    ap.add_argument("--lookahead", type=int, default=7)
    ap.add_argument("--alias", type=float, default=0.1, help="m RMS: nodes with closer mean profiles are one class")
    a = ap.parse_args()
    try:
        w, g = json.load(open(a.wander)), json.load(open(a.graph))
        events = w["event_list"]
        located = locate(events, g) if events and "yaw" in events[0] else []
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"event_profiles: {a.wander} / {a.graph}: {e}")
    if not events or "profile" not in events[0] or "yaw" not in events[0]:
        sys.exit(f"event_profiles: {a.wander}: events carry no profile/yaw (made by an older situated?)")
    by, pose = collections.defaultdict(list), collections.defaultdict(list)
    for e, node in zip(events, located):
        if node is not None:
            by[node].append(np.array(e["profile"], dtype=float))
            pose[node].append((e["x"], e["y"], e["yaw"]))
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
    nearest_class(located, [np.array(e["profile"], dtype=float) for e in events], mean, a.samples, a.alias)
    perfect_perception(located, [int(e["decision"]) for e in events], a.samples, a.lookahead)


def nearest_class(nodes, profiles, mean, samples, alias):
    label = {n: n for n in mean}
    for x in sorted(mean):
        for y in sorted(mean):
            if x < y and np.sqrt(np.mean((mean[x] - mean[y]) ** 2)) < alias:
                label[y] = label[x]
    train = collections.defaultdict(list)
    for t in range(min(samples, len(nodes))):
        if nodes[t] is not None:
            train[label[nodes[t]]].append(profiles[t])
    centre = {c: np.mean(v, axis=0) for c, v in train.items()}
    test = [t for t in range(samples, len(nodes)) if nodes[t] is not None]
    if not centre or not test:
        print("nearest class mean: too few events, not judged")
        return
    result = []
    for name, dist in (("Euclidean", lambda d: float(np.sum(d * d))), ("Manhattan", lambda d: float(np.sum(np.abs(d))))):
        right = sum(min(centre, key=lambda c: dist(profiles[t] - centre[c])) == label[nodes[t]] for t in test)
        result.append(f"{name} {right / len(test):.3f}")
    print(f"nearest class mean ({len(set(label.values()))} classes of {len(mean)} nodes, aliases within {alias} m merged; "
          f"means of the first {samples} events, {len(test)} later events): " + ", ".join(result))


def perfect_perception(nodes, X, samples, lookahead):
    if len(nodes) < samples + lookahead + 2:
        print(f"perfect perception: fewer than {samples + lookahead + 2} events, not judged")
        return
    table = collections.defaultdict(collections.Counter)
    for t in range(samples - 1):
        if nodes[t] is not None and nodes[t + 1] is not None:
            table[(nodes[t], X[t])][nodes[t + 1]] += 1
    right = unseen = judged = 0
    for t in range(samples, len(nodes) - 1):
        if nodes[t] is None or nodes[t + 1] is None:
            continue
        judged += 1
        seen = table.get((nodes[t], X[t]))
        if not seen:
            unseen += 1
        elif seen.most_common(1)[0][0] == nodes[t + 1]:
            right += 1
    routes = good = 0
    for t in range(samples, len(nodes) - lookahead - 1, lookahead + 1):
        cur, ok = nodes[t], nodes[t] is not None
        for k in range(lookahead):
            seen = table.get((cur, X[t + k])) if ok else None
            if not seen:
                ok = False
                break
            cur = seen.most_common(1)[0][0]
            ok = cur == nodes[t + k + 1]
            if not ok:
                break
        routes += 1
        good += ok
    print(f"perfect perception, a count model of the first {samples} events: next node right {right / judged:.3f} "
          f"({unseen / judged:.3f} never seen), {lookahead}-step routes right {good / routes:.2f} of {routes}")


if __name__ == "__main__":
    main()
