"""The claim rules of tools/plot/claims.py: verdicts follow the metrics, in both directions."""

from __future__ import annotations

import copy
import os
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))
sys.path.insert(0, HERE)

import claims  # noqa: E402
import fixture  # noqa: E402

R, NR, NA = claims.REPRODUCED, claims.NOT_REPRODUCED, claims.NOT_APPLICABLE


def run_of(metrics: dict, name: str) -> dict:
    return next(r for r in metrics["runs"] if r["controller"] == name)


def win(metrics: dict, name: str, window: str) -> dict:
    return next(w for w in run_of(metrics, name)["windows"] if w["name"] == window)


def verdicts(metrics: dict) -> dict:
    return {c.key: c.verdict for c in claims.evaluate_claims(metrics)}


class ClaimsTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # The fixture is built so that ASOSMC is best, CSMC chatters and ASOSMC settles first.
        with tempfile.TemporaryDirectory() as d:
            cls.base = fixture.make_outdir(d, manifest=False)

    def setUp(self):
        self.m = copy.deepcopy(self.base)

    def test_fixture_reproduces_every_claim(self):
        self.assertEqual(verdicts(self.m), {"1": R, "2": R, "3": R, "4": R, "5": R})

    def test_every_claim_states_its_rule(self):
        for c in claims.evaluate_claims(self.m):
            self.assertTrue(c.rule and c.statement and c.evidence, c)

    def test_claim1_flips_when_asosmc_roll_is_worse_after_onset(self):
        csmc = win(self.m, "csmc", "after_disturbance")["axes"]["roll"]["rmse"]
        win(self.m, "asosmc", "after_disturbance")["axes"]["roll"]["rmse"] = 2 * csmc
        self.assertEqual(verdicts(self.m)["1"], NR)
        self.assertEqual(verdicts(self.m)["2"], R)  # position untouched

    def test_claim1_ignores_before_onset_window(self):
        win(self.m, "asosmc", "before_disturbance")["axes"]["yaw"]["rmse"] = 1.0
        self.assertEqual(verdicts(self.m)["1"], R)

    def test_claim1_tie_is_not_lowest(self):
        sosmc = win(self.m, "sosmc", "after_disturbance")["axes"]["yaw"]["rmse"]
        win(self.m, "asosmc", "after_disturbance")["axes"]["yaw"]["rmse"] = sosmc
        self.assertEqual(verdicts(self.m)["1"], NR)

    def test_claim1_not_applicable_without_disturbance(self):
        self.m["disturbance_onset"] = None
        self.assertEqual(verdicts(self.m)["1"], NA)

    def test_claim2_flips_on_z(self):
        sosmc = win(self.m, "sosmc", "whole")["axes"]["z"]["rmse"]
        win(self.m, "asosmc", "whole")["axes"]["z"]["rmse"] = sosmc * 1.01
        claim = claims.claim_position_best(self.m)
        self.assertEqual(claim.verdict, NR)
        self.assertIn("z: asosmc", claim.evidence)
        self.assertIn("NOT lowest", claim.evidence)

    def test_claim2_evidence_names_an_axis_held_better_after_the_onset(self):
        # The whole-run verdict stands, but the evidence must not hide that SOSMC holds z better
        # once the disturbance is on.
        self.assertNotIn("after the disturbance onset", claims.claim_position_best(self.m).evidence)
        mine = win(self.m, "asosmc", "after_disturbance")["axes"]["z"]["rmse"]
        win(self.m, "sosmc", "after_disturbance")["axes"]["z"]["rmse"] = mine / 10
        claim = claims.claim_position_best(self.m)
        self.assertEqual(claim.verdict, R)
        self.assertIn("after the disturbance onset (window after_disturbance) sosmc holds z "
                      "better", claim.evidence)
        self.assertNotIn("holds x better", claim.evidence)
        # A competitor that did not cover the window is not cited.
        win(self.m, "sosmc", "after_disturbance")["complete"] = False
        self.assertNotIn("holds z better", claims.claim_position_best(self.m).evidence)

    def test_diverged_asosmc_is_not_reproduced(self):
        run = run_of(self.m, "asosmc")
        run["status"] = "diverged"
        run["divergence"] = {"time": 2.5, "reason": "attitude_limit", "message": "x"}
        v = verdicts(self.m)
        self.assertEqual((v["1"], v["2"]), (NR, NR))
        # Chattering is compared only on windows the runs covered: this one stopped at 2.5 s.
        self.assertEqual(v["3"], NA)
        self.assertIn("diverged at t = 2.5 s", claims.claim_position_best(self.m).evidence)

    def test_diverged_competitor_counts_as_worse(self):
        run = run_of(self.m, "sosmc")
        run["status"] = "diverged"
        run["divergence"] = {"time": 4.0, "reason": "non_finite_state", "message": "x"}
        win(self.m, "sosmc", "after_disturbance")["complete"] = False
        # Even a tiny (meaningless) RMSE of the diverged run does not beat ASOSMC.
        win(self.m, "sosmc", "after_disturbance")["axes"]["roll"]["rmse"] = 1e-12
        claim = claims.claim_attitude_under_disturbance(self.m)
        self.assertEqual(claim.verdict, R)
        self.assertIn("counted as worse: sosmc diverged at t = 4 s", claim.evidence)

    def test_missing_asosmc_makes_its_claims_not_applicable(self):
        self.m["runs"] = [r for r in self.m["runs"] if r["law"] != "asosmc"]
        v = verdicts(self.m)
        self.assertEqual((v["1"], v["2"], v["4"], v["5"]), (NA, NA, NA, NA))
        self.assertEqual(v["3"], R)  # CSMC against SOSMC alone

    def test_asosmc_variant_is_not_a_competitor(self):
        variant = copy.deepcopy(run_of(self.m, "csmc"))  # bad numbers, but law asosmc
        variant["controller"], variant["law"] = "asosmc-beta-k32", "asosmc"
        self.m["runs"].append(variant)
        self.assertEqual(verdicts(self.m), {"1": R, "2": R, "3": R, "4": R, "5": R})

    def test_named_run_represents_its_law(self):
        # When two runs share the law, the one named after it is judged, wherever it is.
        variant = copy.deepcopy(run_of(self.m, "csmc"))
        variant["controller"], variant["law"] = "asosmc-bad", "asosmc"
        self.m["runs"].insert(0, variant)
        self.assertEqual(verdicts(self.m)["1"], R)
        self.m["runs"] = [r for r in self.m["runs"] if r["controller"] != "asosmc"]
        self.assertEqual(verdicts(self.m)["1"], NR)  # now asosmc-bad is the ASOSMC run

    def test_claim3_flips_when_sosmc_switches_more(self):
        csmc = win(self.m, "csmc", "after_disturbance")["inputs"]["u3"]["total_variation_rate"]
        win(self.m, "sosmc", "after_disturbance")["inputs"]["u3"]["total_variation_rate"] = (
            csmc * 1.5)
        self.assertEqual(verdicts(self.m)["3"], NR)

    def test_claim3_flips_when_asosmc_switches_more(self):
        csmc = win(self.m, "csmc", "after_disturbance")["inputs"]["u4"]["total_variation_rate"]
        win(self.m, "asosmc", "after_disturbance")["inputs"]["u4"]["total_variation_rate"] = (
            csmc * 1.01)
        claim = claims.claim_chattering(self.m)
        self.assertEqual(claim.verdict, NR)
        self.assertIn("reduced on every input: no", claim.evidence)

    def test_claim3_ignores_the_start_up_transient(self):
        # Before the onset (the start-up and the z step) ASOSMC's inputs swing most: not chattering.
        for u in claims.ATTITUDE_INPUTS:
            for w in ("whole", "before_disturbance"):
                win(self.m, "asosmc", w)["inputs"][u]["total_variation_rate"] = 1e3
        self.assertEqual(verdicts(self.m)["3"], R)

    def test_claim3_needs_every_run_to_cover_the_window(self):
        run = run_of(self.m, "csmc")
        run["status"], run["end_time"] = "diverged", 4.0
        run["divergence"] = {"time": 4.0, "reason": "position_limit", "message": "x"}
        for w in run["windows"]:
            w["complete"] = False
        claim = claims.claim_chattering(self.m)
        self.assertEqual(claim.verdict, NA)
        self.assertIn("csmc does not cover the window after_disturbance (csmc diverged at t = 4 s)",
                      claim.evidence)

    def test_claim3_not_applicable_without_disturbance_or_series(self):
        self.m["disturbance_onset"] = None
        self.assertEqual(verdicts(self.m)["3"], NA)

    def chattering(self, csmc_tv=1.0, sosmc_tv=0.1, asosmc_tv=0.01, csmc_share=0.5):
        def inputs(tv, share):
            return {u: {"total_variation_rate": tv, "hf_power_share": share}
                    for u in ("u1", "u2", "u3", "u4")}
        return {"window": (30.0, 32.0),
                "runs": {"csmc": inputs(csmc_tv, csmc_share), "sosmc": inputs(sosmc_tv, 0.5),
                         "asosmc": inputs(asosmc_tv, 0.5)}}

    def test_claim3_from_the_time_series_window(self):
        claim = claims.claim_chattering(self.m, self.chattering())
        self.assertEqual(claim.verdict, R)
        self.assertIn("window 30-32 s (from the CSV)", claim.evidence)
        # The series decide, not metrics.json: make SOSMC switch more than CSMC there.
        self.assertEqual(claims.claim_chattering(self.m, self.chattering(sosmc_tv=2.0)).verdict,
                         NR)
        self.assertEqual(claims.claim_chattering(self.m, self.chattering(csmc_share=0.001)).verdict,
                         NR)
        self.assertEqual(verdicts(self.m)["3"], R)  # metrics.json alone still reproduces

    def test_claim3_series_window_not_covered(self):
        data = self.chattering()
        data["runs"]["csmc"] = None
        claim = claims.claim_chattering(self.m, data)
        self.assertEqual(claim.verdict, NA)
        self.assertIn("csmc does not cover the window 30-32 s", claim.evidence)
        self.assertEqual(claims.evaluate_claims(self.m, data)[2].verdict, NA)

    def test_window_complete(self):
        run = {"status": "diverged", "end_time": 48.02, "divergence": {"time": 48.02}}
        self.assertTrue(claims.window_complete(run, {"t_end": 30.0, "complete": False}))
        self.assertFalse(claims.window_complete(run, {"t_end": 60.0, "complete": False}))
        self.assertFalse(claims.window_complete({"status": "diverged"}, {"t_end": 1.0}))
        self.assertTrue(claims.window_complete({"status": "completed"}, {"t_end": 60.0}))
        self.assertFalse(claims.window_complete({"status": "completed"}, None))

    def test_claim3_not_applicable_without_csmc(self):
        self.m["runs"] = [r for r in self.m["runs"] if r["law"] != "csmc"]
        self.assertEqual(verdicts(self.m)["3"], NA)

    def test_claim4_flips_when_asosmc_settles_later(self):
        sosmc = run_of(self.m, "sosmc")["z_step"]["settling_time"]
        run_of(self.m, "asosmc")["z_step"]["settling_time"] = sosmc + 0.5
        self.assertEqual(verdicts(self.m)["4"], NR)

    def test_claim4_unsettled_runs(self):
        step = run_of(self.m, "sosmc")["z_step"]
        step["settled"], step["settling_time"] = False, None
        self.assertEqual(verdicts(self.m)["4"], R)  # SOSMC never settles: ASOSMC is faster
        step = run_of(self.m, "asosmc")["z_step"]
        step["settled"], step["settling_time"] = False, None
        self.assertEqual(verdicts(self.m)["4"], NA)  # neither settles

    def test_claim4_asosmc_unsettled_is_not_reproduced(self):
        step = run_of(self.m, "asosmc")["z_step"]
        step["settled"], step["settling_time"] = False, None
        self.assertEqual(verdicts(self.m)["4"], NR)

    def test_step_claims_not_applicable_without_step(self):
        for r in self.m["runs"]:
            r["z_step"] = {"applicable": False, "settled": False, "settling_time": None,
                           "overshoot_percent": None}
        v = verdicts(self.m)
        self.assertEqual((v["4"], v["5"]), (NA, NA))

    def test_claim5_flips_with_small_overshoot(self):
        run_of(self.m, "asosmc")["z_step"]["overshoot_percent"] = (
            claims.LARGE_Z_OVERSHOOT_PERCENT / 2)
        self.assertEqual(verdicts(self.m)["5"], NR)

    def test_malformed_numbers_are_not_applicable_not_crashes(self):
        win(self.m, "asosmc", "whole")["axes"]["x"]["rmse"] = "nan"
        win(self.m, "csmc", "after_disturbance")["inputs"]["u2"]["hf_power_share"] = None
        v = verdicts(self.m)
        self.assertEqual((v["2"], v["3"]), (NA, NA))

    def test_empty_metrics(self):
        self.assertEqual(verdicts({}), {"1": NA, "2": NA, "3": NA, "4": NA, "5": NA})


if __name__ == "__main__":
    unittest.main()
