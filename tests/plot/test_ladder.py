"""The realism ladder's table (tools/realism/ladder.py): every rung flown with the real CLI, one
row per rung and controller, the numbers those of the rung's own metrics.json, bad rung files
refused with exit 2."""

from __future__ import annotations

import csv
import json
import math
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
LADDER = os.path.join(ROOT, "tools", "realism", "ladder.py")
CLI = os.environ.get("QUADSMC_CLI", "")

# Two rungs of scenarios/realism-ladder.toml, each cut to 2 s (the disturbance from 1 s).
SHORT = ['simulation.duration=2.0', 'disturbance.onset=1.0']
RUNGS = f"""
base = "{os.path.join(ROOT, 'scenarios', 'realism-ladder.toml')}"

[[rung]]
name = "paper-model"
what = "the paper's model"
set = {json.dumps(SHORT)}

[[rung]]
name = "motor-lag"
what = "rigid body, lagging rotors"
set = {json.dumps(SHORT + ['plant.model="rigid-body"'])}
"""


def ladder(rungs_text: str, out: str):
    with open(os.path.join(out, "rungs.toml"), "w") as f:
        f.write(rungs_text)
    return subprocess.run([sys.executable, LADDER, "--quadsmc", CLI, "--rungs",
                           os.path.join(out, "rungs.toml"), "--out", os.path.join(out, "ladder")],
                          capture_output=True, text=True)


@unittest.skipUnless(CLI and os.access(CLI, os.X_OK), "the quadsmc CLI is not built")
class LadderTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.proc = ladder(RUNGS, cls.tmp.name)
        cls.out = os.path.join(cls.tmp.name, "ladder")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def rows(self):
        with open(os.path.join(self.out, "ladder.csv")) as f:
            return list(csv.DictReader(f))

    def test_every_rung_and_controller_has_one_row(self):
        self.assertEqual(self.proc.returncode, 0, self.proc.stderr)
        rows = self.rows()
        self.assertEqual([r["rung"] for r in rows], ["paper-model"] * 7 + ["motor-lag"] * 7)
        self.assertEqual(len({(r["rung"], r["controller"]) for r in rows}), 14)
        with open(os.path.join(self.out, "ladder.md")) as f:
            md = f.read()
        self.assertIn("## paper-model: the paper's model", md)
        self.assertIn("## motor-lag: rigid body, lagging rotors", md)

    def test_numbers_are_the_rungs_own_metrics(self):
        for r in self.rows():
            with open(os.path.join(self.out, r["rung"], "metrics.json")) as f:
                run = next(x for x in json.load(f)["runs"] if x["controller"] == r["controller"])
            window = next(w for w in run["windows"] if w["name"] == "after_disturbance")
            if run["status"] != "completed":
                self.assertTrue(r["status"].startswith("diverged at"), r)
                self.assertEqual(r["position_rmse"], "")
                continue
            rmse = math.sqrt(sum(window["axes"][a]["rmse"] ** 2 for a in ("x", "y", "z")))
            self.assertAlmostEqual(float(r["position_rmse"]), rmse, delta=1e-12 * max(rmse, 1.0))
            # Saturation exists for the rigid body's limited rotors only.
            if r["rung"] == "paper-model":
                self.assertEqual(r["saturation"], "")
            else:
                self.assertEqual(float(r["saturation"]), max(run["rotor_saturation"].values()))

    def test_a_bad_rung_file_exits_two_naming_the_field(self):
        with tempfile.TemporaryDirectory() as d:
            twice = RUNGS.replace('name = "motor-lag"', 'name = "paper-model"')
            p = ladder(twice, d)
            self.assertEqual(p.returncode, 2)
            self.assertIn("rung[1].name", p.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "ladder")))

    def test_a_folder_that_is_not_a_ladders_is_left_alone(self):
        with tempfile.TemporaryDirectory() as d:
            os.makedirs(os.path.join(d, "ladder"))
            keep = os.path.join(d, "ladder", "notes.txt")
            with open(keep, "w") as f:
                f.write("mine")
            p = ladder(RUNGS, d)
            self.assertEqual(p.returncode, 2)
            self.assertIn("not a ladder's folder", p.stderr)
            self.assertTrue(os.path.isfile(keep))


if __name__ == "__main__":
    unittest.main()
