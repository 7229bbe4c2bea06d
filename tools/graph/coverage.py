#!/usr/bin/python3
"""How many of a true graph's transitions a random walk covers within N steps.

Walks of `steps` decisions on graph.json (`situated map graph --out graph.json`) from a random
start node, decisions drawn uniformly (the robot's wandering) or, for comparison, the decision
least taken so far at the node (an oracle explorer that knows where it is). Prints, over
`walks` walks, the median [min, max] of distinct transitions (from -> to) seen, of those seen at
most twice, and the transitions a long walk reaches (the recurrent set).

usage: coverage.py graph.json [steps=193] [walks=200] [seed=1]
"""
import json
import random
import sys


def walk(nxt, nodes, policy, steps, rng):
    at = rng.choice(nodes)
    seen, taken = {}, {}
    for _ in range(steps):
        options = [d for d in (0, 1) if (at, d) in nxt]
        if not options:
            break
        if policy == "random":
            d = rng.choice(options)
        else:
            d = min(options, key=lambda o: (taken.get((at, o), 0), rng.random()))
        taken[(at, d)] = taken.get((at, d), 0) + 1
        to = nxt[(at, d)]
        seen[(at, to)] = seen.get((at, to), 0) + 1
        at = to
    return seen


def spread(values):
    v = sorted(values)
    return f"{v[len(v) // 2]} [{v[0]}, {v[-1]}]"


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    g = json.load(open(sys.argv[1]))
    steps = int(sys.argv[2]) if len(sys.argv) > 2 else 193
    walks = int(sys.argv[3]) if len(sys.argv) > 3 else 200
    rng = random.Random(int(sys.argv[4]) if len(sys.argv) > 4 else 1)
    nxt = {(e["from"], e["decision"]): e["to"] for e in g["edges"]}
    nodes = [n["id"] for n in g["nodes"]]
    transitions = {(e["from"], e["to"]) for e in g["edges"]}
    print(f"{len(nodes)} nodes, {len(transitions)} transitions; long walk (100,000 steps) reaches "
          f"{len(walk(nxt, nodes, 'random', 100000, rng))}")
    for policy in ("random", "least-taken"):
        runs = [walk(nxt, nodes, policy, steps, rng) for _ in range(walks)]
        print(f"{policy:12s} {steps} steps: transitions seen {spread([len(r) for r in runs])}, "
              f"seen at most twice {spread([sum(1 for c in r.values() if c <= 2) for r in runs])}")


if __name__ == "__main__":
    main()
