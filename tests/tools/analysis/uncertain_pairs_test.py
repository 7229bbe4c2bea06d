#!/usr/bin/env python3
"""tools/analysis/uncertain_pairs.py on synthetic probe events whose split is known.

Node 0 (heading +x) with x = 1 leads to node 1 from three departures at x = -0.1 and to node 2
from two at x = +0.1, the focus the same: one uncertain pair, agreement 0.6,
an along-gap of 0.2 m and no focus gap. Node 3 with x = 0 always leads to node 1: certain.
Run: /usr/bin/python3 tests/tools/analysis/uncertain_pairs_test.py
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools", "analysis", "uncertain_pairs.py")


def ev(x, y, yaw, node, from_event=-1, decision=0, focus=0.0):
    return {"x": x, "y": y, "yaw": yaw, "kind": "branch", "node": node, "from_event": from_event,
            "decision": decision, "focus": focus}


def events(split=True):
    out = []
    if split:
        for k, (dx, to) in enumerate([(-0.1, 1), (-0.1, 1), (-0.1, 1), (0.1, 2), (0.1, 2)]):
            out.append(ev(dx, 0.0, 0.0, 0))
            out.append(ev(3.0, 1.0 + 0.01 * k, 1.57, to, len(out) - 1, 1, 0.5))
    for k in range(3):
        out.append(ev(6.0, 0.0, 3.14, 3))
        out.append(ev(3.0, 1.0, 1.57, 1, len(out) - 1, 0, -0.2))
    return out


class UncertainPairs(unittest.TestCase):
    def run_script(self, path, *extra):
        return subprocess.run([sys.executable, SCRIPT, path, *extra], capture_output=True, text=True)

    def test_the_split_is_found_where_it_is(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "events.json")
            json.dump(events(), open(path, "w"))
            r = self.run_script(path, "--json", os.path.join(d, "out.json"))
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("node 0, x = 1: 5 trials, agreement 0.600; outcome gaps: along 0.20 m, across 0.00 m, "
                          "heading 0 deg, focus 0 deg", r.stdout)
            self.assertNotIn("node 3", r.stdout)
            got = json.load(open(os.path.join(d, "out.json")))["uncertain_pairs"]
            self.assertEqual(len(got), 1)
            self.assertEqual([(o["to"], o["count"]) for o in got[0]["outcomes"]], [(1, 3), (2, 2)])
            # Along the node's heading from its centre (x = -0.02): -0.08 and +0.12.
            self.assertAlmostEqual(got[0]["outcomes"][0]["along_m"], -0.08, places=9)
            self.assertAlmostEqual(got[0]["outcomes"][1]["along_m"], 0.12, places=9)

    def test_a_certain_world_and_a_bad_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "events.json")
            json.dump(events(split=False), open(path, "w"))
            r = self.run_script(path)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("no (node, decision) with more than one next node", r.stdout)
            bad = os.path.join(d, "bad.json")
            open(bad, "w").write('{"not": "events"}')
            r = self.run_script(bad)
            self.assertEqual(r.returncode, 1)
            self.assertIn(bad, r.stderr)


if __name__ == "__main__":
    unittest.main()
