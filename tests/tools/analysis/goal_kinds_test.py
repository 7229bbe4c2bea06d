#!/usr/bin/env python3
"""tools/analysis/goal_kinds.py on a synthetic sweep whose answer is known.

Three nodes: 0 and 1 look alike (images within 0.15 in every unit), 2 does not. Seed 1 aims at
nodes 0 (reached), 1 (missed) and 2 (reached); seed 2 at node 2 (missed). So lookalike goals
are 1 of 2 reached, distinct goals 1 of 2.
Run: /usr/bin/python3 tests/tools/analysis/goal_kinds_test.py
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools", "analysis", "goal_kinds.py")
NODES = [(0, 0.0, 0.0, 0.0), (1, 5.0, 0.0, 0.0), (2, 10.0, 0.0, 0.0)]
IMAGES = {0: [0.1, 0.5], 1: [0.2, 0.6], 2: [0.9, 0.1]}


def write_seed(d, goals):
    os.makedirs(d)
    seq = []
    for i in range(30):
        n = i % 3
        _, x, y, h = NODES[n]
        seq.append({"seq": i, "x": 0, "p": IMAGES[n], "pose": {"x": x + 0.05, "y": y, "yaw": h}})
    seq.append({"seq": 30, "x": 0, "p": [0.5, 0.5], "pose": None})  # no pose: left out
    json.dump({"sequence": seq}, open(os.path.join(d, "sequence.json"), "w"))
    json.dump({"pairs": [{"goal_node": g, "success": s} for g, s in goals]}, open(os.path.join(d, "planning.json"), "w"))


class GoalKinds(unittest.TestCase):
    def test_goals_are_counted_by_kind_over_the_sweep(self):
        with tempfile.TemporaryDirectory() as d:
            graph = {"nodes": [{"id": i, "x": x, "y": y, "heading": h} for i, x, y, h in NODES],
                     "locate": {"radius_m": 0.4, "heading_rad": math.pi / 4}}
            json.dump(graph, open(os.path.join(d, "graph.json"), "w"))
            write_seed(os.path.join(d, "sweep", "seed-1"), [(0, True), (1, False), (2, True)])
            write_seed(os.path.join(d, "sweep", "seed-2"), [(2, False)])
            r = subprocess.run([sys.executable, SCRIPT, os.path.join(d, "graph.json"), os.path.join(d, "sweep")],
                               capture_output=True, text=True)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("distinct goals 1/2 reached (0.50)", r.stdout)
            self.assertIn("lookalike goals 1/2 reached (0.50)", r.stdout)


if __name__ == "__main__":
    unittest.main()
