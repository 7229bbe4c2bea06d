#!/usr/bin/env python3
"""A count-based baseline for Table 1 on recorded sensory-motor sequences, and how deterministic
the encoded inputs are.

For each learning.json (a run folder, or a sweep of seed-*/ folders) the sequence is discretised
(each lattice coordinate rounded to its nearest lattice value, the terminal flag), a back-off
n-gram of order K is counted on the first N events ((last K+1 inputs and decisions) -> next
discrete input; the prediction is the mean input met after it in training), and the test of
section 5.1 is replayed on the events after them: WARM actual inputs, then LOOKAHEAD steps in
closed loop (each predicted discrete input fed back) under the decisions the robot took, against
the inputs it met; travels follow one another. Also printed: the distinct discrete inputs of the
whole sequence and the first-order determinism (the share of transitions that go to the most
frequent successor of their (input, decision)): 1.0 for a noise-free, unaliased encoding.

Usage: /usr/bin/python3 tools/analysis/ngram_baseline.py DIR [--samples 193] [--orders 0,1,2]
       [--tests 50] [--lookahead 7] [--warm 5] [--side 6] [--lo 0.1] [--hi 0.9]
"""
import argparse
import collections
import glob
import json
import os
import sys

import numpy as np


def files(d):
    f = sorted(glob.glob(os.path.join(d, "seed-*", "learning.json")))
    if not f and os.path.isfile(os.path.join(d, "learning.json")):
        f = [os.path.join(d, "learning.json")]
    if not f:
        sys.exit(f"ngram_baseline: no learning.json in {d} or its seed-*/ folders")
    return f


def load(path, grid):
    try:
        seq = json.load(open(path))["sequence"]
        P = np.array([e["p"] for e in seq], dtype=float)
        X = [int(e["x"]) for e in seq]
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.exit(f"ngram_baseline: {path}: no readable 'sequence' of {{p, x}} ({e})")
    if P.ndim != 2 or P.shape[1] < 5 or not np.isfinite(P).all():
        sys.exit(f"ngram_baseline: {path}: sequence[].p must be finite vectors of 5 units")
    keys = [tuple(int(np.argmin(abs(grid - v))) for v in p[:3]) + (int(p[4] > 0.5),) for p in P]
    return P, X, keys


def evaluate(P, X, keys, n, order, tests, lookahead, warm):
    counts = [collections.defaultdict(collections.Counter) for _ in range(order + 1)]
    after = collections.defaultdict(list)
    for t in range(n - 1):
        after[keys[t + 1]].append(P[t + 1])
        for k in range(order + 1):
            if t - k >= 0:
                counts[k][tuple((keys[t - j], X[t - j]) for j in range(k, -1, -1))][keys[t + 1]] += 1
    mean_of = {k: np.mean(v, axis=0) for k, v in after.items()}
    overall = P[:n].mean(axis=0)

    def predict(hist):
        for k in range(min(order, len(hist) - 1), -1, -1):
            h = tuple(hist[-(k + 1):])
            if h in counts[k]:
                return counts[k][h].most_common(1)[0][0]
        return None

    errs, t = [], n
    while len(errs) < tests and t + warm + lookahead + 1 < len(P):
        hist = [(keys[j], X[j]) for j in range(t, t + warm + 1)]
        e = []
        for i in range(lookahead):
            a = t + warm + i
            nk = predict(hist)
            e.append(np.mean((mean_of.get(nk, overall) - P[a + 1]) ** 2))
            hist.append((nk, X[a + 1]))
        errs.append(np.mean(e))
        t += warm + lookahead + 1
    return float(np.mean(errs)) if errs else float("nan")


def determinism(X, keys):
    tr = collections.defaultdict(collections.Counter)
    for t in range(len(keys) - 1):
        tr[(keys[t], X[t])][keys[t + 1]] += 1
    return sum(c.most_common(1)[0][1] for c in tr.values()) / max(1, len(keys) - 1)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("dir")
    ap.add_argument("--samples", type=int, default=193)
    ap.add_argument("--orders", default="0,1,2")
    ap.add_argument("--tests", type=int, default=50)
    ap.add_argument("--lookahead", type=int, default=7)
    ap.add_argument("--warm", type=int, default=5)
    ap.add_argument("--side", type=int, default=6)
    ap.add_argument("--lo", type=float, default=0.1)
    ap.add_argument("--hi", type=float, default=0.9)
    a = ap.parse_args()
    grid = np.linspace(a.lo, a.hi, a.side)
    data = [(f, *load(f, grid)) for f in files(a.dir)]
    print("| sequence | events | distinct inputs | first-order determinism |")
    print("|---|---|---|---|")
    for f, P, X, keys in data:
        print(f"| {os.path.relpath(f, a.dir)} | {len(P)} | {len(set(keys))} | {determinism(X, keys):.3f} |")
    print()
    print(f"| n-gram order | MSPE median [min, max] over {len(data)} sequences, {a.samples} samples |")
    print("|---|---|")
    for k in [int(v) for v in a.orders.split(",")]:
        r = [evaluate(P, X, keys, a.samples, k, a.tests, a.lookahead, a.warm) for _, P, X, keys in data]
        print(f"| {k} | {np.nanmedian(r):.4f} [{np.nanmin(r):.4f}, {np.nanmax(r):.4f}] |")


if __name__ == "__main__":
    main()
