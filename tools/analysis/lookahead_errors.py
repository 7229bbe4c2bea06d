#!/usr/bin/env python3
"""Which lookahead steps a model gets wrong: the error of each step by how often the robot had
made that move in the training samples.

Reads the retrain.json of `situated experiment retrain` (each test travel's situated event and
the square error of each lookahead step) and the graph.json of `situated map graph` for the
robot of those runs. Each run's recorded learning.json (its `source`) must record every event's
true pose (as `situated experiment learn` writes it). Each event is located at its node
of the graph (the graph's own gates), and each lookahead step j of a travel situated at event n
is the move (node of event n + j, decision x_{n+j}) -> event n + j + 1. The step is put in a
class by how many times that (node, decision) pair occurs among the training samples (0 = never
made: no model of those samples can know where it leads), and for each class the script prints
the steps, their mean square error per unit, the share of the whole lookahead error they carry
and the fraction of steps above --bad. A learner that has found the graph has a low error in the
well-seen classes; a high one there is the model's, not the data's.

Usage: /usr/bin/python3 tools/analysis/lookahead_errors.py retrain.json graph.json
       [--samples 193] [--bad 0.03] [--cap 10]
"""
import argparse
import collections
import json
import sys

from graph_locate import locate, sequence_events


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("retrain")
    ap.add_argument("graph")
    ap.add_argument("--samples", type=int, default=193, help="the trial (training samples) to read")
    ap.add_argument("--bad", type=float, default=0.03, help="a step's square error per unit counted as wrong above this")
    ap.add_argument("--cap", type=int, default=10, help="pairs seen this often or more share one class")
    a = ap.parse_args()
    if a.samples < 2 or a.bad <= 0 or a.cap < 1:
        sys.exit("lookahead_errors: --samples >= 2, --bad > 0 and --cap >= 1")
    try:
        runs = json.load(open(a.retrain))["runs"]
        graph = json.load(open(a.graph))
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"lookahead_errors: {a.retrain} / {a.graph}: {e}")

    steps = collections.defaultdict(list)  # class -> square errors of its steps
    travels = 0
    for run in runs:
        source = run.get("source", "?")
        trial = next((t for t in run.get("trials", []) if t.get("samples") == a.samples), None)
        if trial is None:
            sys.exit(f"lookahead_errors: {a.retrain}: run {run.get('name', '?')} has no trial of {a.samples} samples")
        try:
            seq = json.load(open(source))["sequence"]
        except (OSError, ValueError, KeyError, TypeError) as e:
            sys.exit(f"lookahead_errors: {source} (run {run.get('name', '?')}): {e}")
        events = sequence_events(seq)
        if events is None:
            sys.exit(f"lookahead_errors: {source}: its events record no pose (a learning run written before events carried poses)")
        nodes = locate(events, graph)
        xs = [int(e["decision"]) for e in events]
        seen = collections.Counter((nodes[i], xs[i]) for i in range(min(a.samples, len(seq)) - 1))
        for t in trial.get("test_travels", []):
            if not t.get("situated"):
                continue
            travels += 1
            n = int(t["situated_at"])
            for j, err in enumerate(t["step_mse"]):
                k = n + j
                if k + 1 >= len(seq) or nodes[k] is None:
                    continue  # an event off the graph: no class
                steps[min(seen[(nodes[k], xs[k])], a.cap)].append(float(err))
    total = sum(sum(v) for v in steps.values())
    count = sum(len(v) for v in steps.values())
    if count == 0:
        sys.exit(f"lookahead_errors: {a.retrain}: no situated test travel with its steps on the graph")
    print(f"{travels} situated travels, {count} lookahead steps on the graph, mean square error per unit {total / count:.4f}")
    print()
    print("| (node, decision) made in training | steps | mean square error | share of the error | steps above %g |" % a.bad)
    print("|---|---|---|---|---|")
    for c in sorted(steps):
        v = steps[c]
        label = f"{c}+" if c == a.cap else str(c)
        print(f"| {label} | {len(v)} | {sum(v) / len(v):.4f} | {sum(v) / total if total else 0:.2f} | "
              f"{sum(e > a.bad for e in v) / len(v):.2f} |")


if __name__ == "__main__":
    main()
