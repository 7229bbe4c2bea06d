#!/usr/bin/env python3
"""What Table 1's MSPE could be with perfect perception of the place, on the robot's own inputs.

Reads a learning.json of `situated experiment learn` (the encoded sequence: each event's input p
and decision x), the wander.json of `situated experiment wander` run with the same workspace,
seed and body (the same events in the same order: the first events' decisions are checked to
agree) and the graph.json of `situated map graph` for that robot. Each event is located at the
nearest node within the graph's gates (radius, heading).

From the first --samples events it builds, given the true nodes:
- the image of each node: the mean input p the robot met there;
- a count model: (node, decision) -> how often each next node followed.
Then, on --travels windows of --lookahead steps that follow one another after the samples (one
every --every events), it predicts each step's p three ways and prints the MSPE (mean square
error per sensory unit, as Table 1):
- "jitter floor": each step's own true node's image (perception and dynamics both perfect; what
  is left is how much the input of one place differs between visits);
- "oracle": the Bayes prediction from the true start node under the decisions taken, the belief
  over nodes carried by the count model and each step predicted as the belief's mean image (the
  best any model of the first --samples events can do once situated, short of knowing more than
  those events);
- "oracle, most likely node": the same with the single most frequent next node.

With --order k the count model conditions on the last k nodes and the decisions between them
(the true history up to the travel's start, then the belief's), backing off to shorter histories
where a longer one was never seen; a node never seen with the decision falls back to its
next-node counts under any decision, then to the image mean of all nodes.

A learning.json that records each event's true pose (as `situated experiment learn` writes them)
needs no wander run: give it and the graph only.

Usage: /usr/bin/python3 tools/analysis/oracle_mspe.py learning.json [wander.json] graph.json
       [--samples 193] [--lookahead 7] [--travels 50] [--every 12] [--order 1]
"""
import argparse
import collections
import json
import sys

import numpy as np

from graph_locate import locate, sequence_events


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("files", nargs="+", metavar="learning.json [wander.json] graph.json")
    ap.add_argument("--samples", type=int, default=193)
    ap.add_argument("--lookahead", type=int, default=7)
    ap.add_argument("--travels", type=int, default=50)
    ap.add_argument("--every", type=int, default=12, help="events from one travel's start to the next")
    ap.add_argument("--order", type=int, default=1, help="nodes of history the count model conditions on (backs off)")
    a = ap.parse_args()
    if len(a.files) not in (2, 3):
        sys.exit("oracle_mspe: give learning.json [wander.json] graph.json")
    a.learning, a.graph = a.files[0], a.files[-1]
    a.wander = a.files[1] if len(a.files) == 3 else a.learning
    try:
        seq = json.load(open(a.learning))["sequence"]
        if len(a.files) == 3:
            events = json.load(open(a.wander))["event_list"]
        else:  # the learning run's own poses
            events = sequence_events(seq)
            if events is None:
                sys.exit(f"oracle_mspe: {a.learning}: its events record no pose; give the wander run too "
                         "(learning.json wander.json graph.json)")
        graph = json.load(open(a.graph))
        P = np.array([s["p"] for s in seq], dtype=float)
        X = [int(s["x"]) for s in seq]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"oracle_mspe: {a.learning} / {a.wander} / {a.graph}: {e}")
    if a.order < 1 or a.samples < 2 or a.lookahead < 1 or a.travels < 1 or a.every < 1:
        sys.exit("oracle_mspe: --order, --lookahead, --travels, --every must be >= 1 and --samples >= 2")
    n = min(len(seq), len(events))
    agree = sum(1 for i in range(min(n, a.samples)) if int(events[i]["decision"]) == X[i])
    if n < a.samples + a.lookahead or agree < min(n, a.samples):
        sys.exit(f"oracle_mspe: the wander run is not the learning run's travel ({agree} of the first "
                 f"{min(n, a.samples)} decisions agree, {n} events in both)")
    nodes = locate(events[:n], graph)
    train = range(a.samples)
    image_sum, image_n = collections.defaultdict(lambda: np.zeros(P.shape[1])), collections.Counter()
    for i in train:
        if nodes[i] is not None:
            image_sum[nodes[i]] += P[i]
            image_n[nodes[i]] += 1
    ids = sorted(image_n)
    index = {b: k for k, b in enumerate(ids)}
    images = np.array([image_sum[b] / image_n[b] for b in ids])
    fallback = images.mean(axis=0)
    # (history of the last --order nodes and the decisions between them, decision) -> next node
    counts = collections.defaultdict(collections.Counter)

    def history(i, k):  # the k-node history ending at event i, or None where an event is off the graph
        if i - k + 1 < 0:
            return None
        h = []
        for j in range(i - k + 1, i + 1):
            if nodes[j] not in index:
                return None
            h += [nodes[j], X[j]] if j < i else [nodes[j]]
        return tuple(h)

    for i in range(a.samples - 1):
        if nodes[i + 1] not in index:
            continue
        for k in range(1, a.order + 1):
            h = history(i, k)
            if h is not None:
                counts[(h, X[i])][nodes[i + 1]] += 1
        if nodes[i] in index:
            counts[((nodes[i],), None)][nodes[i + 1]] += 1  # any decision

    def next_of(h, x):  # the longest history seen with this decision, then the node under any decision
        while h:
            c = counts.get((h, x))
            if c:
                return c
            h = h[2:]
        return None

    def step(belief, x):
        out = collections.defaultdict(float)
        for h, w in belief.items():
            c = next_of(h, x) or counts.get(((h[-1],), None))
            if not c:
                continue  # the mass leaves the known nodes: predicted by the fallback
            total = sum(c.values())
            for b, m in c.items():
                out[(h + (x, b))[-(2 * a.order - 1):]] += w * m / total
        return dict(out)

    def predict(belief):
        mass = sum(belief.values())
        return sum((w * images[index[h[-1]]] for h, w in belief.items()), np.zeros(P.shape[1])) + (1.0 - mass) * fallback

    floor, bayes, argmax, used, unknown = [], [], [], 0, 0
    start = a.samples
    while used < a.travels and start + a.lookahead < n:
        window = range(start - a.order + 1, start + a.lookahead + 1)
        if any(nodes[i] not in index for i in window):
            unknown += 1
            start += a.every
            continue
        belief = {history(start, a.order): 1.0}
        hard = dict(belief)
        e_floor = e_bayes = e_arg = 0.0
        for i in range(start, start + a.lookahead):
            belief = step(belief, X[i])
            hard = step(hard, X[i])
            if hard:
                top = max(hard, key=hard.get)
                hard = {top: 1.0}
            target = P[i + 1]
            e_floor += float(np.mean((images[index[nodes[i + 1]]] - target) ** 2))
            e_bayes += float(np.mean((predict(belief) - target) ** 2))
            e_arg += float(np.mean((predict(hard) - target) ** 2))
        floor.append(e_floor / a.lookahead)
        bayes.append(e_bayes / a.lookahead)
        argmax.append(e_arg / a.lookahead)
        used += 1
        start += a.every
    if not used:
        sys.exit("oracle_mspe: no travel window with every event located")
    print(f"{a.learning}: {used} travels of {a.lookahead} steps after {a.samples} samples "
          f"({unknown} windows skipped: an event off the graph), {len(ids)} nodes seen")
    print(f"jitter floor {np.mean(floor):.4f}  oracle {np.mean(bayes):.4f}  oracle, most likely node {np.mean(argmax):.4f}")


if __name__ == "__main__":
    main()
