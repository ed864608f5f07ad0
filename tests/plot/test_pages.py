"""The data builders of the sweep and tune pages (tools/plot/sweep_page.py, tune_page.py): the
histogram bins and counts, the Wilson interval, the paired verdicts, the running minimum, the
decimation of long histories; and the pages of a real sweep: counts against samples.csv read by
the test itself, intervals against summary.json, byte-identical rewrites, nothing from outside.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))

import numpy as np  # noqa: E402

import cli_support  # noqa: E402
import sweep_page  # noqa: E402
import tune_data  # noqa: E402
import tune_page  # noqa: E402


def bin_of(edges: list, v: float) -> int:
    """The bin holding v: edges[k] <= v < edges[k+1], the last bin closed (a plain loop)."""
    for k in range(len(edges) - 1):
        if edges[k] <= v < edges[k + 1] or (k == len(edges) - 2 and v == edges[-1]):
            return k
    raise AssertionError(f"{v} outside {edges[0]}..{edges[-1]}")


class HistogramTest(unittest.TestCase):
    def check_counts(self, values: dict, h: dict):
        edges = h["edges"]
        self.assertTrue(all(a < b for a, b in zip(edges, edges[1:])), "increasing edges")
        for c, v in values.items():
            expected = [0] * (len(edges) - 1)
            for x in v:
                if math.isfinite(x):
                    expected[bin_of(edges, x)] += 1
            self.assertEqual(h["counts"][c], expected, c)
            self.assertEqual(sum(h["counts"][c]), sum(math.isfinite(x) for x in v), c)

    def test_counts_are_those_of_each_bin(self):
        rng = np.random.default_rng(5)
        values = {"a": list(rng.normal(1.0, 0.3, 40)) + [math.nan, math.inf],
                  "b": list(rng.normal(2.0, 0.1, 7)), "c": []}
        h = sweep_page.histogram({k: np.array(v) for k, v in values.items()})
        self.assertFalse(h["log"])
        self.check_counts(values, h)
        finite = [x for v in values.values() for x in v if math.isfinite(x)]
        self.assertEqual((h["edges"][0], h["edges"][-1]), (min(finite), max(finite)))
        # 2 sqrt(40) = 12.6: 13 bins, within [MIN_BINS, MAX_BINS].
        self.assertEqual(len(h["edges"]) - 1, 13)

    def test_log_bins_when_positive_values_spread_more_than_30x(self):
        values = {"a": [0.01, 0.02, 0.5], "b": [0.9, 1.0]}
        h = sweep_page.histogram({k: np.array(v) for k, v in values.items()})
        self.assertTrue(h["log"])
        self.check_counts(values, h)
        ratios = np.diff(np.log(h["edges"]))
        np.testing.assert_allclose(ratios, ratios[0], rtol=1e-9)  # equal widths in log
        values = {"a": [0.0, 0.02, 0.5], "b": [0.9, 1.0]}  # a zero: linear
        self.assertFalse(sweep_page.histogram({k: np.array(v) for k, v in values.items()})["log"])
        values = {"a": [1.0, 29.0]}  # within 30x: linear
        self.assertFalse(sweep_page.histogram({k: np.array(v) for k, v in values.items()})["log"])

    def test_one_value_and_no_value(self):
        h = sweep_page.histogram({"a": np.array([2.5, 2.5]), "b": np.array([math.nan])})
        self.assertEqual(len(h["edges"]), 2)
        self.assertEqual(h["counts"], {"a": [2], "b": [0]})
        self.assertLess(h["edges"][0], 2.5)
        self.assertGreater(h["edges"][1], 2.5)
        h = sweep_page.histogram({"a": np.array([math.nan]), "b": np.array([])})
        self.assertEqual(h["edges"], [])


class WilsonAndVerdictTest(unittest.TestCase):
    def test_wilson_interval(self):
        # 8 of 10: (0.490, 0.943) in the tables of Newcombe (1998), method 3.
        lo, hi = sweep_page.wilson(8, 10)
        self.assertAlmostEqual(lo, 0.4902, places=4)
        self.assertAlmostEqual(hi, 0.9433, places=4)
        self.assertAlmostEqual(sweep_page.wilson(0, 12)[0], 0.0, places=12)
        self.assertAlmostEqual(sweep_page.wilson(12, 12)[1], 1.0, places=12)
        self.assertIsNone(sweep_page.wilson(0, 0))

    def test_verdicts(self):
        def v(a_wins, b_wins, ties):
            return sweep_page.verdict({"a": "p", "b": "q", "a_wins": a_wins, "b_wins": b_wins,
                                       "ties": ties}, a_wins + b_wins + ties)

        clear = v(2, 15, 3)
        self.assertEqual((clear["winner"], clear["clear"], clear["wins"]), ("q", True, 15))
        self.assertAlmostEqual(clear["fraction"], 15 / 20)
        self.assertEqual(clear["ci"], sweep_page.wilson(15, 20))
        # 2 of 2 decided: ahead, but the interval of its share (0.34..1) reaches one half.
        close = v(2, 0, 14)
        self.assertEqual((close["winner"], close["clear"]), ("p", False))
        self.assertIn("not clear", close["text"])
        self.assertEqual((v(0, 0, 9)["winner"], v(0, 0, 9)["text"]), (None, "all ties"))
        self.assertEqual(v(4, 4, 1)["winner"], None)


class TuneDataTest(unittest.TestCase):
    def test_running_minimum(self):
        rng = np.random.default_rng(3)
        cost = rng.uniform(0.1, 10.0, 200)
        ok = rng.uniform(size=200) > 0.3
        ok[:4] = False  # the first evaluations failed: no best yet
        best = tune_page.running_min(cost, ok)
        current = math.inf
        for k in range(cost.size):
            if ok[k]:
                current = min(current, cost[k])
            if math.isinf(current):
                self.assertTrue(math.isnan(best[k]), k)
            else:
                self.assertEqual(best[k], current, k)

    def history(self, n: int, penalty: float):
        cost = 1.0 + 0.5 * np.sin(np.arange(n) * 0.37)
        cost[n // 4], cost[3 * n // 5] = 0.01, 9.0  # the extremes a display must keep
        status = ["flown"] * n
        for k in range(5, n, 97):
            status[k] = "diverged"
            cost[k] = penalty + 3.0
        return tune_data.ControllerHistory(
            "c", np.arange(n, dtype=float), cost, np.array([s != "flown" for s in status]),
            status, [""] * n)

    def test_decimation_keeps_the_extremes_and_the_best(self):
        n, penalty = 5000, 1000.0
        h = self.history(n, penalty)
        data = tune_data.TuneData(penalty, n, "cmaes", [h], {})
        p = json.loads(json.dumps(tune_page.payload(data)))  # as the page receives it
        [line] = p["controllers"]
        self.assertTrue(p["decimated"])
        self.assertLessEqual(len(p["evaluation"]), 2 * tune_page.DISPLAY_BUCKETS)
        self.assertEqual(len(line["cost"]), len(p["evaluation"]))
        shown = [v for v in line["cost"] if v is not None]
        self.assertIn(0.01, shown)
        self.assertIn(9.0, shown)
        self.assertLess(max(shown), penalty, "failed candidates are not drawn as costs")
        best = [v for v in line["best"] if v is not None]
        self.assertEqual(best[-1], 0.01)
        self.assertTrue(all(a >= b for a, b in zip(best, best[1:])), "never increases")
        self.assertEqual(line["failed"], sum(s != "flown" for s in h.status))
        self.assertTrue(p["log"])

    def test_a_short_history_is_drawn_whole(self):
        h = self.history(50, 1000.0)
        p = tune_page.payload(tune_data.TuneData(1000.0, 50, "cmaes", [h], {}))
        self.assertFalse(p["decimated"])
        self.assertEqual(p["evaluation"], list(range(50)))
        expected = [float(c) if s == "flown" else None for c, s in zip(h.cost, h.status)]
        self.assertEqual(p["controllers"][0]["cost"], expected)


NO_OUTSIDE = re.compile(r"""<(script|link|img|iframe)[^>]*\s(src|href)=["'](?!data:)""", re.I)


@cli_support.requires_cli
class SweepPageTest(cli_support.SweptOnce, unittest.TestCase):
    """The page of a real sweep (tests/plot/data/sweep.toml), written by `quadsmc sweep`."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        import sweep_data

        cls.data = sweep_data.load(cls.a)
        with open(os.path.join(cls.a, "samples.csv"), encoding="ascii", newline="") as f:
            cls.rows = list(csv.DictReader(f))
        with open(os.path.join(cls.a, "summary.json"), encoding="utf-8") as f:
            cls.summary = json.load(f)

    def test_the_sweep_writes_the_page_and_no_figure(self):
        for name in ("report.html", "report.md"):
            self.assertTrue(os.path.isfile(os.path.join(self.a, name)), name)
        self.assertFalse(os.path.exists(os.path.join(self.a, "figures")))
        self.assertIn("report written to", self.sweep.stderr)

    def test_histograms_count_every_completed_value(self):
        p = sweep_page.payload(self.data)
        self.assertEqual(sorted(m["name"] for m in p["metrics"]), sorted(self.data.metrics))
        for m in p["metrics"]:
            for c in self.data.controllers:
                cells = [r[f"{c}.{m['name']}"] for r in self.rows
                         if r[f"{c}.status"] == "completed"]
                values = [float(x) for x in cells if x != "nan"]
                self.assertEqual(sum(m["counts"][c]), len(values), f"{m['name']} {c}")
                self.assertEqual(m["missing"][c], len(cells) - len(values))
                for x in values:
                    self.assertGreater(m["counts"][c][bin_of(m["edges"], x)], 0)

    def test_divergence_times_are_those_of_samples_csv(self):
        p = sweep_page.payload(self.data)
        diverged = {c: [float(r[f"{c}.end_time"]) for r in self.rows
                        if r[f"{c}.status"] == "diverged"] for c in self.data.controllers}
        self.assertTrue(any(diverged.values()), "the fixture has diverged runs")
        for c, times in diverged.items():
            self.assertEqual(sum(p["divergence"]["counts"][c]), len(times), c)

    def test_answer_tables(self):
        rows = sweep_page.completion_rows(self.data)
        for k, (row, entry) in enumerate(zip(rows, self.summary["controllers"])):
            c = entry["name"]
            done = sum(r[f"{c}.status"] == "completed" for r in self.rows)
            self.assertEqual((row[2], row[4]), (str(done), str(len(self.rows) - done)))
            # Our Wilson interval is the one the sweep computed (C++), for the completion rate.
            lo, hi = sweep_page.wilson(done, len(self.rows))
            self.assertAlmostEqual(lo, entry["completion_rate_ci95"][0], places=12)
            self.assertAlmostEqual(hi, entry["completion_rate_ci95"][1], places=12)
        self.assertEqual(len(sweep_page.verdict_rows(self.data)), len(self.summary["paired"]))

    def test_the_page_is_self_contained_and_byte_identical(self):
        with open(os.path.join(self.a, "report.html"), encoding="utf-8") as f:
            first = f.read()
        self.assertIsNone(NO_OUTSIDE.search(first))
        self.assertIn('id="report-data"', first)
        self.assertLess(first.index('id="answer"'), first.index('id="interactive"'))
        sweep_page.write(self.a, self.data, self.fail)
        with open(os.path.join(self.a, "report.html"), encoding="utf-8") as f:
            self.assertEqual(f.read(), first)


if __name__ == "__main__":
    unittest.main()
