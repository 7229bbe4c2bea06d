#!/usr/bin/env python3
"""tools/analysis/oracle_mspe.py on synthetic travels whose answers are known.

A ring of three nodes with one input image each: where the ring is deterministic the oracle's
MSPE is zero; where one (node, decision) goes to either of two nodes half the time, the
oracle's error is the variance of that coin, which a longer history cannot remove when the coin
is fair and independent; a wander run of another travel is refused; a learning.json with the
events' poses needs no wander run, one without them is refused naming the file.
Run: /usr/bin/python3 tests/tools/analysis/oracle_mspe_test.py
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools", "analysis", "oracle_mspe.py")
NODES = [(0, 0.0, 0.0, 0.0), (1, 10.0, 0.0, 0.0), (2, 20.0, 0.0, 0.0)]
IMAGES = {0: [0.1, 0.1], 1: [0.9, 0.1], 2: [0.1, 0.9]}


def write_run(d, coin, count=400, seed=3, flip_decision_at=None, poses=False):
    """Node 0 -> 1 -> 2 -> 0 under any decision, except (1, x=1), which goes to 2 or 0 when coin."""
    rng = random.Random(seed)
    node, seq, events = 0, [], []
    for i in range(count):
        x = rng.randint(0, 1)
        _, nx, ny, nh = NODES[node]
        seq.append({"seq": i, "p": IMAGES[node], "x": x})
        if poses:
            seq[-1]["pose"] = {"x": nx + 0.01, "y": ny, "yaw": nh}
        ex = 1 - x if flip_decision_at == i else x
        events.append({"seq": i, "x": nx + 0.01, "y": ny, "yaw": nh, "decision": ex})
        if node == 1 and x == 1 and coin:
            node = rng.choice([2, 0])
        else:
            node = (node + 1) % 3
    graph = {"nodes": [{"id": i, "x": x, "y": y, "heading": h} for i, x, y, h in NODES],
             "locate": {"radius_m": 0.4, "heading_rad": math.pi / 4}}
    paths = [os.path.join(d, f) for f in ("learning.json", "wander.json", "graph.json")]
    for path, doc in zip(paths, ({"sequence": seq}, {"event_list": events}, graph)):
        with open(path, "w") as f:
            json.dump(doc, f)
    return paths


def run(paths, *extra):
    r = subprocess.run([sys.executable, SCRIPT, *paths, *extra], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


def numbers(text):
    last = text.strip().splitlines()[-1].split()
    return float(last[2]), float(last[4])  # jitter floor, oracle


class OracleMspe(unittest.TestCase):
    def test_a_deterministic_ring_is_predicted_exactly(self):
        with tempfile.TemporaryDirectory() as d:
            code, out = run(write_run(d, coin=False))
            self.assertEqual(code, 0, out)
            floor, oracle = numbers(out)
            self.assertEqual(floor, 0.0, out)
            self.assertEqual(oracle, 0.0, out)

    def test_a_coin_at_one_branch_leaves_its_variance(self):
        with tempfile.TemporaryDirectory() as d:
            for order in ("1", "3"):
                code, out = run(write_run(d, coin=True), "--order", order)
                self.assertEqual(code, 0, out)
                floor, oracle = numbers(out)
                self.assertEqual(floor, 0.0, out)
                # A fair coin between images (0.1, 0.9) and (0.1, 0.1) costs 0.16 per unit per
                # coin step at best; the travels meet it on part of their steps.
                self.assertGreater(oracle, 0.005, out)
                self.assertLess(oracle, 0.16, out)

    def test_another_travel_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            code, out = run(write_run(d, coin=False, flip_decision_at=5))
            self.assertNotEqual(code, 0, out)
            self.assertIn("not the learning run's travel", out)

    def test_the_learning_runs_own_poses_give_the_same_answer(self):
        with tempfile.TemporaryDirectory() as d:
            learning, wander, graph = write_run(d, coin=True, poses=True)
            code3, out3 = run([learning, wander, graph])
            code2, out2 = run([learning, graph])
            self.assertEqual((code3, code2), (0, 0), out3 + out2)
            self.assertEqual(numbers(out2), numbers(out3), out2)
            self.assertGreater(numbers(out2)[1], 0.005, out2)

    def test_a_sequence_without_poses_needs_the_wander_run(self):
        with tempfile.TemporaryDirectory() as d:
            learning, _, graph = write_run(d, coin=False)
            code, out = run([learning, graph])
            self.assertNotEqual(code, 0, out)
            self.assertIn("record no pose", out)

    def test_bad_options_are_refused(self):
        with tempfile.TemporaryDirectory() as d:
            code, out = run(write_run(d, coin=False), "--order", "0")
            self.assertNotEqual(code, 0, out)
            self.assertIn("--order", out)


if __name__ == "__main__":
    unittest.main()
