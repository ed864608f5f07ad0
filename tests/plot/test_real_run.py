"""The plot step on a real `quadsmc run` of the paper scenario (skipped when the CLI is not built).

CTest passes QUADSMC_CLI (the built binary) and QUADSMC_SCENARIO (scenarios/paper.toml).
"""

from __future__ import annotations

import os
import re
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))

import cli_support  # noqa: E402
import plotcheck  # noqa: E402

VERDICTS = ("reproduced", "not reproduced", "not applicable")


@cli_support.requires_cli
class RealRunTest(cli_support.RenderedTwice, unittest.TestCase, plotcheck.FigureChecks):
    plot_args = ("--formats", "png,pdf,svg")

    @classmethod
    def make_outdir(cls, path: str):
        # 0: every run completed; 3: a run diverged (outputs still written).
        cli_support.run_cli_ok("run", cli_support.SCENARIO, "--out", path, "--no-plot",
                               "--quiet", codes=(0, 3))

    def test_exit_code_zero(self):
        for r in self.results:
            self.assertEqual(r.returncode, 0, r.stderr)

    def test_every_figure_in_every_format(self):
        self.check_every_figure_in_every_format(self.a)

    def test_pngs_have_size_and_ink(self):
        self.check_pngs(self.a)

    def test_pdfs_have_no_type3_fonts(self):
        self.check_pdfs(self.a)

    def test_svgs_parse(self):
        self.check_svgs(self.a)

    def test_two_renders_are_byte_identical(self):
        self.check_identical(self.a, self.b)

    def test_window_metrics_match_the_cli_metrics(self):
        # Claim 3 uses input metrics computed here from the CSV; they must be the CLI's.
        import json

        import outdir_io
        import window_metrics

        with open(os.path.join(self.a, "metrics.json"), encoding="utf-8") as f:
            metrics = json.load(f)
        for run in metrics["runs"]:
            w = next(w for w in run["windows"] if w["name"] == "before_disturbance")
            series = outdir_io.load_series(os.path.join(self.a, f"{run['controller']}.csv"))
            mine = window_metrics.input_metrics(series, w["t_start"], w["t_end"], 10.0)
            self.assertIsNotNone(mine, run["controller"])
            for u, values in w["inputs"].items():
                self.assertEqual(mine[u]["samples"], w["samples"])
                for stat in ("total_variation_rate", "hf_power_share"):
                    self.assertAlmostEqual(mine[u][stat], values[stat],
                                           delta=1e-9 * max(1.0, abs(values[stat])),
                                           msg=f"{run['controller']} {u} {stat}")

    def test_report_has_five_verdicts_and_embedded_figures(self):
        with open(os.path.join(self.a, "report.md"), encoding="utf-8") as f:
            md = f.read()
        rows = [line for line in md.splitlines() if re.match(r"\| [1-5] \| .*\(Sec\. ", line)]
        self.assertEqual(len(rows), 5)
        verdicts = {}
        for row in rows:
            verdict = re.search(r"\*\*(reproduced|not reproduced|not applicable)\*\*", row)
            self.assertIsNotNone(verdict, row)
            verdicts[row[2]] = verdict.group(1)
        # What docs/reproduction.md and README.md say of the paper's run: chattering (3) and the
        # large initial z movement (5) are not reproduced. A change in the model, the gains or the
        # rules that flips them must update the docs too.
        self.assertEqual(verdicts["3"], "not reproduced", rows[2])
        self.assertEqual(verdicts["5"], "not reproduced", rows[4])
        # Claim 2 holds over the whole run, but its evidence says SOSMC holds z better once the
        # disturbance is on (docs/model.md §7: mu2 -> 0 removes ASOSMC's integral action).
        self.assertIn("after the disturbance onset (window after_disturbance) sosmc holds z better",
                      rows[1])
        with open(os.path.join(self.a, "report.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertEqual(html.count('src="data:image/png;base64,'), len(plotcheck.FIGURES))
        self.assertNotRegex(html, r"(src|href)=\"(https?:|//|file:)")


@cli_support.requires_cli
class DefaultOutputTest(cli_support._TemporaryFolder, unittest.TestCase):
    """What `quadsmc run` writes by default (report.html alone) and on --formats / the key."""

    def run_paper(self, name, *args):
        out = os.path.join(self.tmp, name)
        r = cli_support.run_cli("run", cli_support.SCENARIO, "--out", out, *args)
        return out, r

    def test_default_is_the_interactive_report_only(self):
        out, r = self.run_paper("default")
        self.assertEqual(r.returncode, 3, r.stderr)  # CSMC diverges in the paper's comparison
        self.assertFalse(os.path.exists(os.path.join(out, "figures")))
        self.assertIn(f"quadsmc: report written to {out}/report.html\n", r.stderr)
        self.assertNotIn("quadsmc_plot:", r.stderr)  # a fast step says nothing while it works
        with open(os.path.join(out, "report.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn('id="report-data"', html)
        self.assertNotIn("data:image/png", html)
        self.assertEqual([f for f in os.listdir(out) if "tmp" in f], [])
        # The binary copies of the CSV files live in a temporary folder, removed afterwards.
        self.assertEqual([f for f in os.listdir(out) if f.endswith(".npy")], [])

    def test_formats_option_draws_and_reports_progress(self):
        out, r = self.run_paper("png", "--formats", "png")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertEqual(sorted(os.listdir(os.path.join(out, "figures"))),
                         sorted(f"{n}.png" for n in plotcheck.FIGURES))
        self.assertIn("quadsmc_plot: drawing 8 figures (png)", r.stderr)
        self.assertIn("figures (png) to", r.stderr)

    def test_scenario_key_and_option_precedence(self):
        out, r = self.run_paper("key", "--set", 'output.formats="pdf"', "--quiet")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertEqual(r.stderr, "")  # --quiet: no progress while the figures are drawn
        self.assertEqual(sorted(os.listdir(os.path.join(out, "figures"))),
                         sorted(f"{n}.pdf" for n in plotcheck.FIGURES))
        out, r = self.run_paper("wins", "--set", 'output.formats="pdf"', "--formats", "none",
                                "--quiet")
        self.assertEqual(r.returncode, 3, r.stderr)
        self.assertFalse(os.path.exists(os.path.join(out, "figures")))

    def test_bad_formats_are_usage_errors(self):
        out, r = self.run_paper("bad1", "--formats", "png,jpg")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--formats", r.stderr)
        self.assertIn("'png,jpg'", r.stderr)
        self.assertIn("png, pdf, svg", r.stderr)
        self.assertFalse(os.path.exists(out))
        out, r = self.run_paper("bad2", "--set", 'output.formats="gif"')
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn('output.formats = "gif"', r.stderr)
        self.assertIn("png, pdf, svg", r.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
