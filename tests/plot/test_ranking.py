"""The report's ranking (tools/plot/report.py): completed runs by their post-onset errors, the
diverged ones last, whatever order metrics.json lists them in."""

from __future__ import annotations

import copy
import math
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))
sys.path.insert(0, HERE)

import fixture  # noqa: E402
import report  # noqa: E402


def set_rmse(metrics: dict, name: str, window: str, axis: str, value: float):
    run = next(r for r in metrics["runs"] if r["controller"] == name)
    w = next(w for w in run["windows"] if w["name"] == window)
    w["axes"][axis]["rmse"] = value


class RankingTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with tempfile.TemporaryDirectory() as d:
            cls.base = fixture.make_outdir(
                d, controllers=(("csmc", "csmc"), ("sosmc", "sosmc"), ("asosmc", "asosmc"),
                                ("pid", "pid")), diverge=("csmc", 4.0))

    def setUp(self):
        self.m = copy.deepcopy(self.base)

    def test_position_error_orders_the_completed_runs_and_diverged_runs_come_last(self):
        for name, e in (("sosmc", 0.3), ("asosmc", 0.2), ("pid", 0.1)):
            for axis in ("x", "y", "z"):
                set_rmse(self.m, name, "after_disturbance", axis, e)
        window, rows = report.ranking_rows(self.m)
        self.assertEqual(window, "after_disturbance")
        self.assertEqual([r[1] for r in rows], ["pid", "asosmc", "sosmc", "csmc"])
        self.assertEqual([r[0] for r in rows], ["1", "2", "3", "–"])
        self.assertEqual(rows[0][3], report.fmt(math.sqrt(3 * 0.1 ** 2)))
        self.assertIn("diverged", rows[-1][5])

    def test_attitude_error_breaks_a_tie(self):
        for name in ("sosmc", "asosmc", "pid"):
            for axis in ("x", "y", "z"):
                set_rmse(self.m, name, "after_disturbance", axis, 0.5)
        for name, e in (("sosmc", 0.01), ("asosmc", 0.03), ("pid", 0.02)):
            set_rmse(self.m, name, "after_disturbance", "roll", e)
        _, rows = report.ranking_rows(self.m)
        self.assertEqual([r[1] for r in rows[:3]], ["sosmc", "pid", "asosmc"])

    def test_whole_run_without_a_disturbance_window(self):
        for run in self.m["runs"]:
            run["windows"] = [w for w in run["windows"] if w["name"] == "whole"]
        window, rows = report.ranking_rows(self.m)
        self.assertEqual(window, "whole")
        self.assertEqual(len(rows), 4)


if __name__ == "__main__":
    unittest.main()
