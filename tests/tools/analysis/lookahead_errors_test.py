#!/usr/bin/env python3
"""tools/analysis/lookahead_errors.py on a synthetic retrain.json whose classes are known.

A ring of three nodes; in the 50 training samples the robot never takes decision 1 at node 2,
later it does. Test travels give every step made from (2, 1) a square error of 0.2 and every
other step 0.001: the never-made class must carry exactly those steps, and the well-seen class
the small error. A trial size the file lacks and a sequence without poses are refused.
Run: /usr/bin/python3 tests/tools/analysis/lookahead_errors_test.py
"""
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools", "analysis", "lookahead_errors.py")
NODES = [(0, 0.0, 0.0), (1, 10.0, 0.0), (2, 20.0, 0.0)]
SAMPLES, LOOKAHEAD = 50, 4


def write(d, poses=True):
    seq = []
    for i in range(200):
        node = i % 3
        x = 1 if (node == 2 and i >= SAMPLES and i % 2 == 1) else 0
        e = {"seq": i, "p": [0.1 + 0.4 * node, 0.5], "x": x}
        if poses:
            e["pose"] = {"x": NODES[node][1] + 0.02, "y": 0.0, "yaw": 0.0}
        seq.append(e)
    learning = os.path.join(d, "learning.json")
    with open(learning, "w") as f:
        json.dump({"sequence": seq}, f)
    travels, unseen = [], 0
    for n in range(SAMPLES + 2, 190, 8):
        errs = []
        for j in range(LOOKAHEAD):
            k = n + j
            bad = k % 3 == 2 and seq[k]["x"] == 1
            unseen += bad
            errs.append(0.2 if bad else 0.001)
        travels.append({"situated": True, "situated_at": n, "step_mse": errs})
    travels.append({"situated": False, "situated_at": 0, "step_mse": []})
    retrain = os.path.join(d, "retrain.json")
    with open(retrain, "w") as f:
        json.dump({"runs": [{"name": "seed-1", "source": learning,
                             "trials": [{"samples": SAMPLES, "test_travels": travels}]}]}, f)
    graph = os.path.join(d, "graph.json")
    with open(graph, "w") as f:
        json.dump({"nodes": [{"id": i, "x": x, "y": y, "heading": 0.0} for i, x, y in NODES],
                   "locate": {"radius_m": 0.4, "heading_rad": math.pi / 4}}, f)
    return retrain, graph, len(travels) - 1, unseen


def run(*args):
    r = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def rows(text):
    out = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip("|").split("|")]
        if len(cells) == 5 and cells[0] and cells[0][0].isdigit():
            out[cells[0]] = (int(cells[1]), float(cells[2]), float(cells[3]), float(cells[4]))
    return out


class LookaheadErrors(unittest.TestCase):
    def test_the_never_made_move_carries_its_own_error(self):
        with tempfile.TemporaryDirectory() as d:
            retrain, graph, travels, unseen = write(d)
            code, out = run(retrain, graph, "--samples", str(SAMPLES))
            self.assertEqual(code, 0, out)
            self.assertIn(f"{travels} situated travels, {travels * LOOKAHEAD} lookahead steps", out)
            r = rows(out)
            self.assertGreater(unseen, 0)
            self.assertEqual(r["0"][0], unseen, out)
            self.assertAlmostEqual(r["0"][1], 0.2, places=4)
            self.assertEqual(r["0"][3], 1.0, out)
            self.assertAlmostEqual(r["10+"][1], 0.001, places=4)
            self.assertEqual(r["10+"][3], 0.0, out)
            total = unseen * 0.2 + (travels * LOOKAHEAD - unseen) * 0.001
            self.assertAlmostEqual(r["0"][2], unseen * 0.2 / total, places=2)

    def test_a_missing_trial_and_a_sequence_without_poses_are_refused(self):
        with tempfile.TemporaryDirectory() as d:
            retrain, graph, _, _ = write(d)
            code, out = run(retrain, graph, "--samples", "193")
            self.assertNotEqual(code, 0, out)
            self.assertIn("no trial of 193 samples", out)
            retrain, graph, _, _ = write(d, poses=False)
            code, out = run(retrain, graph, "--samples", str(SAMPLES))
            self.assertNotEqual(code, 0, out)
            self.assertIn("record no pose", out)


if __name__ == "__main__":
    unittest.main()
