"""The interactive report's data: min/max decimation that keeps every peak, the shared time axis
of runs of different lengths, and the page's payload (tools/plot/interactive.py)."""

from __future__ import annotations

import base64
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))

import fixture  # noqa: E402
import interactive  # noqa: E402
import outdir_io  # noqa: E402
import quadsmc_plot  # noqa: E402


def decode(text: str) -> np.ndarray:
    return np.frombuffer(base64.b64decode(text), dtype="<f4")


class DecimationTest(unittest.TestCase):
    def setUp(self):
        rng = np.random.default_rng(3)
        self.t = np.arange(12001) * 0.005
        # A slow wave with a chattering band and one narrow spike.
        self.y = np.sin(self.t) + 0.01 * np.sign(np.sin(2 * np.pi * 90 * self.t)) + \
            1e-3 * rng.standard_normal(self.t.size)
        self.y[7777] = 5.0

    def test_short_lines_are_kept_whole(self):
        size, count = interactive.bucket_layout(1000)
        self.assertEqual((size, count), (1, 1000))
        y = np.arange(1000.0)
        np.testing.assert_array_equal(interactive.decimate_minmax(y, size, count), y)

    def test_every_bucket_keeps_its_extremes_in_order(self):
        size, count = interactive.bucket_layout(self.t.size)
        self.assertGreater(size, 1)
        self.assertLessEqual(2 * count, 2 * interactive.DISPLAY_BUCKETS)
        out = interactive.decimate_minmax(self.y, size, count).reshape(count, 2)
        for k in range(0, count, 37):
            seg = self.y[k * size:(k + 1) * size]
            self.assertEqual(out[k].min(), seg.min())
            self.assertEqual(out[k].max(), seg.max())
            first = min(np.argmin(seg), np.argmax(seg))
            self.assertEqual(out[k, 0], seg[first])
        self.assertEqual(out.max(), 5.0)  # the one-sample spike survives

    def test_time_axis_brackets_each_bucket(self):
        size, count = interactive.bucket_layout(self.t.size)
        tt = interactive.decimate_time(self.t, size, count)
        self.assertEqual(tt.size, 2 * count)
        self.assertTrue(np.all(np.diff(tt) >= 0))
        self.assertEqual(tt[0], self.t[0])
        self.assertEqual(tt[-1], self.t[-1])

    def test_a_shorter_run_ends_in_gaps(self):
        size, count = interactive.bucket_layout(self.t.size)
        short = self.y[:5000].copy()
        short[-1] = np.inf  # a diverged run's last sample
        out = interactive.decimate_minmax(short, size, count)
        self.assertEqual(out.size, 2 * count)
        self.assertTrue(np.all(np.isnan(out[2 * (5000 // size + 1):])))
        self.assertFalse(np.isinf(out).any())
        self.assertEqual(np.nanmax(out[:2 * (4999 // size)]),
                         short[:(4999 // size) * size].max())


class PayloadTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="quadsmc_interactive_")
        self.out = os.path.join(self.tmp, "out")
        fixture.make_outdir(self.out, diverge=("csmc", 2.0))

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_charts_runs_and_trajectory(self):
        metrics = outdir_io.load_metrics(self.out)
        runs, notes = quadsmc_plot.load_runs(self.out, metrics, None)
        self.assertEqual(notes, [])
        data = interactive.payload(runs, 3.0, (3.0, 5.0), 6.0)
        names = [r["name"] for r in data["runs"]]
        self.assertEqual(names, [r["controller"] for r in metrics["runs"]])
        self.assertTrue(next(r for r in data["runs"] if r["name"] == "csmc")["diverged"])
        n_time = decode(data["time"]).size
        titles = [g["title"] for g in data["groups"]]
        self.assertEqual(titles[0], "Position")
        self.assertTrue(any(t.startswith("Adaptive gains") for t in titles))
        for group in data["groups"]:
            for chart in group["charts"]:
                for line in chart["lines"]:
                    self.assertEqual(decode(line["values"]).size, n_time, chart["title"])
        mu = next(g for g in data["groups"] if g["title"].startswith("Adaptive gains"))
        self.assertEqual({line["run"] for c in mu["charts"] for line in c["lines"]}, {"asosmc"})
        x_chart = data["groups"][0]["charts"][0]
        self.assertEqual(x_chart["lines"][0]["label"], "reference")
        self.assertIsNone(x_chart["lines"][0]["run"])
        # The box of the trajectory holds the reference (the completed runs decide it).
        traj = data["trajectory"]
        ref_x = decode(traj["reference"][0])
        self.assertLessEqual(traj["box"][0][0], ref_x.min())
        self.assertGreaterEqual(traj["box"][0][1], ref_x.max())
        # Each path ends on its run's last sample.
        csmc_t = decode(traj["runs"]["csmc"][3])
        series = next(r for r in runs if r["name"] == "csmc")["series"]
        self.assertAlmostEqual(float(csmc_t[-1]), float(series["t"][-1]), places=5)

    def test_series_cache_gives_the_same_series(self):
        # The CLI's binary copy (app/plot_step.cpp) reads back as the CSV's text does.
        path = outdir_io.csv_path(self.out, "sosmc")
        text = outdir_io.load_series(path)
        cache = os.path.join(self.tmp, "cache")
        os.mkdir(cache)
        header = list(text)
        np.save(os.path.join(cache, "sosmc.npy"), np.column_stack([text[h] for h in header]))
        cached = outdir_io.load_series(path, cache)
        self.assertEqual(list(cached), header)
        for h in header:
            np.testing.assert_array_equal(cached[h], text[h])
        # A copy of another shape is ignored: the text is read.
        np.save(os.path.join(cache, "sosmc.npy"), np.zeros((3, 2)))
        np.testing.assert_array_equal(outdir_io.load_series(path, cache)["t"], text["t"])


if __name__ == "__main__":
    unittest.main()
