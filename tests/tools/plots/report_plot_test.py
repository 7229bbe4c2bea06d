#!/usr/bin/env python3
"""tools/plots/report_plot.py: `table1` and `sweeps` draw a PNG from summary.json files of
`situated experiment learn --seeds`; `sweeps` refuses an argument that is not LABEL=file and a
file that is not a summary, naming it.
Run: /usr/bin/python3 tests/tools/plots/report_plot_test.py
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = os.path.join(os.path.dirname(__file__), "..", "..", "..", "tools", "plots", "report_plot.py")


def cell(v):
    return {"median": v, "min": v * 0.5, "max": v * 2, "n": 10, "q1": v * 0.8, "q3": v * 1.2}


def summary(path, scale):
    rows = [{"samples": cell(n), "mspe": cell(m * scale), "avg_steps_to_situate": cell(s),
             "mspe_mean_baseline": cell(0.09)} for n, m, s in ((49, 0.07, 9.0), (102, 0.03, 5.0), (193, 0.01, 4.2))]
    with open(path, "w") as f:
        json.dump({"table": rows}, f)


def run(*args):
    r = subprocess.run([sys.executable, SCRIPT, *args], capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


class ReportPlot(unittest.TestCase):
    def test_both_modes_write_a_figure(self):
        with tempfile.TemporaryDirectory() as d:
            a, b = os.path.join(d, "a.json"), os.path.join(d, "b.json")
            summary(a, 1.0)
            summary(b, 0.5)
            for args, png in ((["table1", os.path.join(d, "t.png"), a, b], "t.png"),
                              (["sweeps", os.path.join(d, "s.png"), f"150 ms={a}", f"25 ms={b}"], "s.png")):
                code, out = run(*args)
                self.assertEqual(code, 0, out)
                with open(os.path.join(d, png), "rb") as f:
                    self.assertEqual(f.read(8), b"\x89PNG\r\n\x1a\n")

    def test_bad_sweeps_are_named(self):
        with tempfile.TemporaryDirectory() as d:
            code, out = run("sweeps", os.path.join(d, "s.png"), "no-label")
            self.assertNotEqual(code, 0)
            self.assertIn("'no-label' is not LABEL=summary.json", out)
            bad = os.path.join(d, "bad.json")
            with open(bad, "w") as f:
                f.write("{\"table\": 3}")
            code, out = run("sweeps", os.path.join(d, "s.png"), f"x={bad}")
            self.assertNotEqual(code, 0)
            self.assertIn(bad, out)
            self.assertFalse(os.path.exists(os.path.join(d, "s.png")))


if __name__ == "__main__":
    unittest.main()
