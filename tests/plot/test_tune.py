"""The convergence figure of a `quadsmc tune` folder: a real tuning (seven controllers, 20
evaluations each, a short flight) drawn by the CLI's plotting step (--formats png), its
best-so-far line checked against history.csv, a byte-identical redraw, the page written by
default without figures, and a malformed tune.json refused with exit 2.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))

import cli_support  # noqa: E402
import tune_figures  # noqa: E402

ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
SCRIPT = os.path.join(ROOT, "tools", "plot", "quadsmc_plot.py")


@cli_support.requires_cli
class TuneFigureTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="quadsmc-plot-tune-")
        cls.out = os.path.join(cls.tmp, "tune")
        cli_support.run_cli_ok(
            "tune", os.path.join(ROOT, "scenarios", "tune-fair.toml"), "--out", cls.out,
            "--set", "tune.budget=20", "--set", "simulation.duration=32.0", "--quiet",
            "--formats", "png")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def test_the_cli_draws_the_convergence_figure(self):
        self.assertTrue(os.path.isfile(os.path.join(self.out, "figures", "tune_convergence.png")))

    def test_the_best_so_far_is_the_running_minimum_of_the_history(self):
        data = tune_figures.load(self.out)
        with open(os.path.join(self.out, "tune.json"), encoding="utf-8") as f:
            j = json.load(f)
        self.assertEqual([h.name for h in data.controllers], [c["name"] for c in j["controllers"]])
        for h, c in zip(data.controllers, j["controllers"]):
            with open(os.path.join(self.out, h.name, "history.csv"), newline="") as f:
                costs = [float(r["cost"]) for r in csv.DictReader(f)]
            self.assertEqual(len(h.cost), len(costs))
            self.assertEqual(min(costs), c["best"]["cost"])

    def test_a_redraw_is_byte_identical(self):
        files = [os.path.join(self.out, "figures", "tune_convergence.png"),
                 os.path.join(self.out, "report.html"), os.path.join(self.out, "report.md")]
        first = []
        for path in files:
            with open(path, "rb") as f:
                first.append(f.read())
        subprocess.run([sys.executable, SCRIPT, self.out, "--quiet", "--formats", "png"],
                       check=True)
        for path, before in zip(files, first):
            with open(path, "rb") as f:
                self.assertEqual(f.read(), before, path)

    def test_by_default_the_page_alone(self):
        bare = os.path.join(self.tmp, "bare")
        shutil.copytree(self.out, bare, ignore=shutil.ignore_patterns("figures", "report.*"))
        r = subprocess.run([sys.executable, SCRIPT, bare], capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("report.html", r.stdout)
        self.assertTrue(os.path.isfile(os.path.join(bare, "report.html")))
        self.assertTrue(os.path.isfile(os.path.join(bare, "report.md")))
        self.assertFalse(os.path.exists(os.path.join(bare, "figures")))

    def test_a_malformed_tune_json_is_exit_2_naming_the_file(self):
        bad = os.path.join(self.tmp, "bad")
        os.makedirs(bad, exist_ok=True)
        with open(os.path.join(bad, "tune.json"), "w") as f:
            f.write('{"budget": 3}')
        r = subprocess.run([sys.executable, SCRIPT, bad], capture_output=True, text=True)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("tune.json", r.stderr)
        self.assertEqual(sorted(os.listdir(bad)), ["tune.json"], "nothing written")


if __name__ == "__main__":
    unittest.main()
