"""The plot entry point on synthetic output folders: files, formats, determinism, exit codes."""

from __future__ import annotations

import base64
import json
import os
import re
import shutil
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import cli_support  # noqa: E402
import fixture  # noqa: E402
import plotcheck  # noqa: E402


class RenderedFixtureTest(cli_support.RenderedTwice, unittest.TestCase, plotcheck.FigureChecks):
    """One fixture folder rendered twice (in two copies) with every format."""

    plot_args = ("--formats", "png,pdf,svg")

    @classmethod
    def make_outdir(cls, path: str):
        fixture.make_outdir(path)

    def test_exit_code_zero(self):
        for r in self.results:
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertIn("report.html", r.stdout)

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

    def test_html_is_self_contained(self):
        with open(os.path.join(self.a, "report.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertNotRegex(html, r"(src|href)=\"(https?:|//|file:)")
        self.assertNotIn("<link", html)
        self.assertNotRegex(html, r"<script[^>]*\ssrc=")  # scripts inline only
        self.assertIn('<script id="report-data" type="application/json">', html)
        sources = re.findall(r'<img alt="([^"]+)" src="data:image/png;base64,([^"]+)"', html)
        self.assertEqual([name for name, _ in sources], list(plotcheck.FIGURES))
        # The embedded image is the figure file itself.
        name, data = sources[1]
        with open(os.path.join(self.a, "figures", f"{name}.png"), "rb") as f:
            self.assertEqual(base64.b64decode(data), f.read())

    def test_markdown_links_figures_and_states_verdicts(self):
        with open(os.path.join(self.a, "report.md"), encoding="utf-8") as f:
            md = f.read()
        for name in plotcheck.FIGURES:
            self.assertIn(f"(figures/{name}.png)", md)
        claims_rows = [line for line in md.splitlines()
                       if re.match(r"\| [1-5] \| .*\(Sec\. ", line)]
        self.assertEqual(len(claims_rows), 5)
        for row in claims_rows:
            self.assertIn("**reproduced**", row)
        self.assertIn("| asosmc | 0-6 |", md)


class OptionsTest(unittest.TestCase, plotcheck.FigureChecks):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="quadsmc_plot_")
        self.out = os.path.join(self.tmp, "out")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_formats_png_only(self):
        fixture.make_outdir(self.out, duration=4.0, onset=None)
        r = plotcheck.run_plot(self.out, "--formats", "png", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")
        self.check_every_figure_in_every_format(self.out, formats=("png",))
        self.assertFalse(any(f.endswith((".pdf", ".svg"))
                             for f in os.listdir(os.path.join(self.out, "figures"))))
        with open(os.path.join(self.out, "report.md"), encoding="utf-8") as f:
            md = f.read()
        self.assertIn("disturbance onset | none", md)
        self.assertIn("| 1 | ASOSMC tracks attitude best", md)
        self.assertIn("**not applicable** | no disturbance in this scenario", md)

    def test_diverged_run_is_drawn_and_reported(self):
        fixture.make_outdir(self.out, diverge=("csmc", 2.0))
        r = plotcheck.run_plot(self.out, "--formats", "png,pdf", "--zoom", "3,4")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_every_figure_in_every_format(self.out, formats=("png", "pdf"))
        self.check_pngs(self.out)
        with open(os.path.join(self.out, "report.md"), encoding="utf-8") as f:
            md = f.read()
        self.assertIn("diverged at t = 2 s: attitude beyond limit", md)
        self.assertIn(" †", md)  # incomplete windows marked

    def test_extra_controller_and_missing_csv(self):
        controllers = (("csmc", "csmc"), ("sosmc", "sosmc"), ("asosmc", "asosmc"),
                       ("asosmc-beta-k32", "asosmc"))
        fixture.make_outdir(self.out, controllers=controllers, manifest=False)
        os.remove(os.path.join(self.out, "sosmc.csv"))
        r = plotcheck.run_plot(self.out, "--formats", "png")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("sosmc.csv not found", r.stderr)
        self.check_pngs(self.out)
        with open(os.path.join(self.out, "report.md"), encoding="utf-8") as f:
            md = f.read()
        self.assertIn("manifest.json has no \"options\"", md)
        self.assertIn("| asosmc-beta-k32 |", md)

    def test_single_controller(self):
        fixture.make_outdir(self.out, controllers=(("asosmc", "asosmc"),), duration=3.0,
                            onset=1.5)
        r = plotcheck.run_plot(self.out, "--formats", "svg")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_every_figure_in_every_format(self.out, formats=("svg",))
        self.check_svgs(self.out)

    def test_no_asosmc_run_still_writes_every_figure(self):
        fixture.make_outdir(self.out, controllers=(("csmc", "csmc"), ("sosmc", "sosmc")))
        r = plotcheck.run_plot(self.out, "--formats", "png")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.check_pngs(self.out, monochrome=("asosmc_mu",))  # a "no ASOSMC run" notice


class ExitCodeTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="quadsmc_plot_")
        self.out = os.path.join(self.tmp, "out")
        fixture.make_outdir(self.out, duration=2.0, onset=1.0)

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def assert_usage_error(self, result, *fragments):
        self.assertEqual(result.returncode, 2, result.stderr)
        for fragment in fragments:
            self.assertIn(fragment, result.stderr)
        self.assertFalse(os.path.exists(os.path.join(self.out, "report.md")))

    def test_missing_outdir(self):
        r = plotcheck.run_plot(os.path.join(self.tmp, "nowhere"))
        self.assertEqual(r.returncode, 2)
        self.assertIn("not a directory", r.stderr)

    def test_bad_formats(self):
        self.assert_usage_error(plotcheck.run_plot(self.out, "--formats", "png,jpg"),
                                "--formats = 'png,jpg'", "png,pdf,svg", "none")

    def test_bad_zoom(self):
        for zoom in ("32", "32,30", "a,b", "nan,3", "-1,1"):
            self.assert_usage_error(plotcheck.run_plot(self.out, f"--zoom={zoom}"),
                                    f"--zoom = '{zoom}'")
        self.assert_usage_error(plotcheck.run_plot(self.out, "--zoom", "5,6"),
                                "after the run's end (2 s)")

    def test_unknown_option(self):
        r = plotcheck.run_plot(self.out, "--colour")
        self.assertEqual(r.returncode, 2)

    def test_missing_metrics(self):
        os.remove(os.path.join(self.out, "metrics.json"))
        self.assert_usage_error(plotcheck.run_plot(self.out), "metrics.json: file not found")

    def test_malformed_metrics(self):
        with open(os.path.join(self.out, "metrics.json"), "w", encoding="utf-8") as f:
            f.write('{"runs": [')
        self.assert_usage_error(plotcheck.run_plot(self.out), "metrics.json: invalid JSON")

    def test_bad_status(self):
        path = os.path.join(self.out, "metrics.json")
        with open(path, encoding="utf-8") as f:
            metrics = json.load(f)
        metrics["runs"][1]["status"] = "exploded"
        with open(path, "w", encoding="utf-8") as f:
            json.dump(metrics, f)
        self.assert_usage_error(plotcheck.run_plot(self.out), "runs[1].status = \"exploded\"")

    def test_csv_missing_column(self):
        path = os.path.join(self.out, "sosmc.csv")
        with open(path, encoding="ascii") as f:
            lines = f.read().splitlines()
        lines[0] = lines[0].replace(",u3,", ",u3x,")
        with open(path, "w", encoding="ascii") as f:
            f.write("\n".join(lines) + "\n")
        self.assert_usage_error(plotcheck.run_plot(self.out), "sosmc.csv: missing column(s) u3")

    def test_csv_malformed_number(self):
        path = os.path.join(self.out, "csmc.csv")
        with open(path, encoding="ascii") as f:
            lines = f.read().splitlines()
        lines[5] = lines[5].replace(",", ",oops", 1)
        with open(path, "w", encoding="ascii") as f:
            f.write("\n".join(lines) + "\n")
        self.assert_usage_error(plotcheck.run_plot(self.out), "csmc.csv: malformed numeric data")

    def run_without_matplotlib(self, *args):
        # An interpreter where matplotlib cannot be imported (the pyenv python3 on PATH is one).
        import subprocess

        code = ("import sys, runpy; sys.modules['matplotlib'] = None; "
                f"sys.argv = {[plotcheck.SCRIPT, self.out, *args]!r}; "
                f"runpy.run_path({plotcheck.SCRIPT!r}, run_name='__main__')")
        return subprocess.run([sys.executable, "-B", "-c", code], capture_output=True,
                              text=True, timeout=120)

    def test_without_matplotlib_writes_report_and_exits_4(self):
        r = self.run_without_matplotlib("--formats", "png")
        self.assertEqual(r.returncode, 4, r.stderr)
        self.assertIn("figures skipped", r.stderr)
        self.assertIn("python3-matplotlib", r.stderr)
        with open(os.path.join(self.out, "report.md"), encoding="utf-8") as f:
            md = f.read()
        self.assertIn("figures skipped", md)
        self.assertIn("| 1 | ASOSMC tracks attitude best", md)
        self.assertFalse(os.path.exists(os.path.join(self.out, "figures")))
        with open(os.path.join(self.out, "report.html"), encoding="utf-8") as f:
            self.assertIn('id="report-data"', f.read())  # the interactive part needs no matplotlib

    def test_default_is_the_interactive_report_without_matplotlib(self):
        # No --formats: report.html alone, and matplotlib is never imported.
        r = self.run_without_matplotlib()
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "")  # a fast run says nothing on stderr
        self.assertFalse(os.path.exists(os.path.join(self.out, "figures")))
        with open(os.path.join(self.out, "report.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn('id="report-data"', html)
        self.assertIn("uPlot", html)  # the charting library, inlined
        # The verdicts come before the interactive charts, and the settings after them.
        self.assertLess(html.index('<section id="answer">'), html.index('id="interactive"'))
        self.assertLess(html.index('id="interactive"'), html.index("<h2>Scenario</h2>"))


if __name__ == "__main__":
    unittest.main()
