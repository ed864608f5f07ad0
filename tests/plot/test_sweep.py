"""Sweep figures: a real `quadsmc sweep` of tests/plot/data/sweep.toml (16 samples of 4 s flights,
some diverged), its figures against samples.csv and summary.json, malformed sweep folders, and
the terminal progress line of `quadsmc sweep`.
"""

from __future__ import annotations

import csv
import json
import math
import os
import pty
import re
import select
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))

import cli_support  # noqa: E402
import plotcheck  # noqa: E402

CONTROLLERS = ("csmc", "sosmc", "asosmc")
# The figures of data/sweep.toml: compare holds whole.*, after_disturbance.z.rmse and
# z_step.settling_time; every after-onset RMSE is added.
FIGURES = ("sweep_completion", "sweep_whole", "sweep_after_disturbance", "sweep_z_step",
           "sweep_win_rates")
PNG_SIZE = {"sweep_completion": (700, 560), "sweep_whole": (1400, 510),
            "sweep_after_disturbance": (1400, 930), "sweep_z_step": (1400, 510),
            "sweep_win_rates": (1400, 372)}
SAMPLES = 16


def read_samples(folder: str) -> list:
    """samples.csv as a list of dicts (the test's own reader: the csv module, no tool code)."""
    with open(os.path.join(folder, "samples.csv"), encoding="ascii", newline="") as f:
        return list(csv.DictReader(f))


def read_summary(folder: str) -> dict:
    with open(os.path.join(folder, "summary.json"), encoding="utf-8") as f:
        return json.load(f)


def completed_values(rows: list, controller: str, metric: str) -> list:
    """The numbers of a metric over the completed runs, nan cells left out."""
    cells = [r[f"{controller}.{metric}"] for r in rows if r[f"{controller}.status"] == "completed"]
    return sorted(float(c) for c in cells if c != "nan")


def figure_bytes(folder: str) -> dict:
    """{file name: SHA-256} of the figures (a short message when two folders differ)."""
    import hashlib

    out = {}
    for name in sorted(os.listdir(os.path.join(folder, "figures"))):
        with open(os.path.join(folder, "figures", name), "rb") as f:
            out[name] = hashlib.sha256(f.read()).hexdigest()
    return out


@cli_support.requires_cli
class SweepFiguresTest(cli_support.SweptOnce, unittest.TestCase):
    """One real sweep, its figures (asked with --formats png) drawn by `quadsmc sweep` itself."""

    sweep_args = ("--threads", "2", "--formats", "png")

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.rows = read_samples(cls.a)
        cls.summary = read_summary(cls.a)

    def render(self, name: str):
        """The figure `name` drawn in memory from the folder, as the script draws it."""
        import matplotlib.pyplot as plt
        import plot_style
        import sweep_figures

        data = sweep_figures.load(self.a)
        entry = next(e for e in sweep_figures.catalog(data) if e.name == name)
        with plt.rc_context(plot_style.rc_params()):
            fig = sweep_figures.render(entry, data)
            fig.canvas.draw()
        self.addCleanup(plt.close, fig)
        return fig

    @staticmethod
    def artists(fig, gid: str) -> list:
        return [a for ax in fig.axes for a in ax.get_children() if a.get_gid() == gid]

    def test_sweep_draws_the_figures(self):
        self.assertIn("figures (png) to", self.sweep.stderr)
        for name in FIGURES:
            path = os.path.join(self.a, "figures", f"{name}.png")
            self.assertTrue(os.path.isfile(path), path)
        names = os.listdir(os.path.join(self.a, "figures"))
        self.assertEqual(sorted(names), sorted(f"{n}.png" for n in FIGURES))  # PNG as asked
        for name in ("report.md", "report.html"):  # and the page, as without --formats
            self.assertTrue(os.path.isfile(os.path.join(self.a, name)), name)

    def test_pngs_have_size_and_ink(self):
        import matplotlib.image as mpimg
        import numpy as np

        for name, (width, height) in PNG_SIZE.items():
            img = mpimg.imread(os.path.join(self.a, "figures", f"{name}.png"))
            self.assertEqual(img.shape[:2], (height, width), name)
            rgb = img[..., :3]
            self.assertGreater(float(np.mean(rgb.mean(axis=2) < 0.9)), 0.01, name)
            self.assertGreater(float(np.mean(rgb.max(axis=2) - rgb.min(axis=2) > 0.3)), 0.001,
                               name)

    def test_some_runs_diverged_and_some_values_do_not_exist(self):
        # The folder exercises what the figures must show honestly.
        done = [sum(r[f"{c}.status"] == "completed" for r in self.rows) for c in CONTROLLERS]
        self.assertTrue(any(d < SAMPLES for d in done), done)
        self.assertTrue(any(r[f"{c}.z_step.settling_time"] == "nan" for r in self.rows
                            for c in CONTROLLERS))

    def test_plotted_samples_are_the_samples_csv_values(self):
        for window, metrics in (("whole", ("whole.x.rmse", "whole.roll.rmse")),
                                ("after_disturbance", ("after_disturbance.x.rmse",
                                                       "after_disturbance.z.rmse",
                                                       "after_disturbance.yaw.rmse")),
                                ("z_step", ("z_step.settling_time",))):
            fig = self.render(f"sweep_{window}")
            for metric in metrics:
                ax = next(ax for ax in fig.axes if ax.get_title(loc="left").endswith(
                    f"{' '.join(metric.split('.')[1:]).replace('_', ' ')}, "
                    f"{window.replace('_', ' ')}"))
                for c in CONTROLLERS:
                    expected = completed_values(self.rows, c, metric)
                    dots = [a for a in ax.collections if a.get_gid() == f"samples/{c}"]
                    if not expected:
                        self.assertEqual(dots, [], f"{metric} {c}")
                        continue
                    self.assertEqual(len(dots), 1, f"{metric} {c}")
                    self.assertEqual(sorted(float(y) for y in dots[0].get_offsets()[:, 1]),
                                     expected, f"{metric} {c}")

    def test_median_and_whiskers_are_summary_json(self):
        fig = self.render("sweep_whole")
        ax = next(ax for ax in fig.axes if ax.get_title(loc="left").startswith("(a) x rmse"))
        for i, c in enumerate(CONTROLLERS):
            stats = self.summary["controllers"][i]["metrics"]["whole.x.rmse"]
            [median] = [a for a in ax.lines if a.get_gid() == f"median/{c}"]
            self.assertEqual(set(median.get_ydata()), {stats["median"]})
            for key in ("p5", "p95"):
                [cap] = [a for a in ax.lines if a.get_gid() == f"{key}/{c}"]
                self.assertEqual(set(cap.get_ydata()), {stats[key]}, key)
            # And those are the type-7 quantiles of the samples (docs/sweeps.md).
            values = completed_values(self.rows, c, "whole.x.rmse")
            h = (len(values) - 1) * 0.5
            lo = math.floor(h)
            own = values[lo] + (h - lo) * (values[min(lo + 1, len(values) - 1)] - values[lo])
            self.assertAlmostEqual(stats["median"], own, delta=1e-12 * abs(own))

    def test_diverged_runs_are_counted_under_each_name(self):
        fig = self.render("sweep_whole")
        labels = [t.get_text() for t in fig.axes[1].get_xticklabels()]
        for c, label in zip(CONTROLLERS, labels):
            done = sum(r[f"{c}.status"] == "completed" for r in self.rows)
            self.assertEqual(label.splitlines()[:2], [c, f"{done}/{SAMPLES}"])

    def test_completion_bars_count_every_sample(self):
        fig = self.render("sweep_completion")
        for c in CONTROLLERS:
            total = 0.0
            for part in ("completed", "non_finite_state", "attitude_limit", "position_limit"):
                status = "completed" if part == "completed" else "diverged"
                n = sum(r[f"{c}.status"] == status and (part == "completed"
                                                         or r[f"{c}.reason"] == part)
                        for r in self.rows)
                bars = self.artists(fig, f"{part}/{c}")
                height = sum(b.get_height() for b in bars)
                self.assertAlmostEqual(height, 100.0 * n / SAMPLES, msg=f"{c} {part}")
                total += height
            self.assertAlmostEqual(total, 100.0, msg=c)

    def test_win_rate_bars_are_the_paired_counts(self):
        fig = self.render("sweep_win_rates")
        self.assertTrue(self.summary["paired"])
        for p in self.summary["paired"]:
            a, b, m = p["a"], p["b"], p["metric"]
            # The rule of docs/sweeps.md, computed here from samples.csv.
            wins = {"a_wins": 0, "b_wins": 0, "ties": 0}
            for r in self.rows:
                key = []
                for c in (a, b):
                    done = r[f"{c}.status"] == "completed"
                    v = float(r[f"{c}.{m}"]) if done else math.nan
                    key.append((0 if done and not math.isnan(v) else 1 if done else 2,
                                v if done and not math.isnan(v) else 0.0))
                wins["a_wins" if key[0] < key[1] else "b_wins" if key[1] < key[0] else "ties"] += 1
            for field, n in wins.items():
                self.assertEqual(p[field], n, f"{a} vs {b} {m} {field}")
                [bar] = self.artists(fig, f"{field}/{a}/{b}/{m}")
                self.assertAlmostEqual(bar.get_width(), 100.0 * n / SAMPLES)

    def test_two_renders_and_the_plot_command_are_byte_identical(self):
        b = os.path.join(self.tmp, "b")
        shutil.copytree(self.a, b)
        shutil.rmtree(os.path.join(b, "figures"))
        r = cli_support.run_cli("plot", b, "--formats", "png")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(figure_bytes(self.a), figure_bytes(b))

    def test_resumed_and_merged_sweeps_get_the_same_figures(self):
        resumed = os.path.join(self.tmp, "resumed")
        shutil.copytree(self.a, resumed)
        shutil.rmtree(os.path.join(resumed, "figures"))
        r = cli_support.run_cli("sweep", cli_support.SWEEP_SCENARIO, "--out", resumed, "-q",
                                "--formats", "png")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(figure_bytes(self.a), figure_bytes(resumed))
        shards = [os.path.join(self.tmp, f"shard{i}") for i in range(2)]
        for i, d in enumerate(shards):
            r = cli_support.run_cli("sweep", cli_support.SWEEP_SCENARIO, "--shard", f"{i}/2",
                                    "--out", d, "-q", "--no-plot")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "figures")), "--no-plot")
        merged = os.path.join(self.tmp, "merged")
        r = cli_support.run_cli("merge", *shards, "--out", merged, "--formats", "png")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("figures (png) to", r.stderr)
        self.assertEqual(figure_bytes(self.a), figure_bytes(merged))
        # The pages of the three folders are byte-identical too (no time, no random id).
        for d in (resumed, merged):
            with open(os.path.join(self.a, "report.html"), "rb") as f, \
                    open(os.path.join(d, "report.html"), "rb") as g:
                self.assertEqual(f.read(), g.read(), d)

    def test_without_matplotlib_the_sweep_succeeds_and_says_how_to_get_figures(self):
        # An interpreter that cannot import matplotlib: a wrapper that hides it.
        wrapper = os.path.join(self.tmp, "python-without-matplotlib")
        with open(wrapper, "w", encoding="ascii") as f:
            f.write(f"#!/bin/sh\nexec {sys.executable} -B -c \"import sys, runpy; "
                    "sys.modules['matplotlib'] = None; sys.argv = sys.argv[1:]; "
                    "runpy.run_path(sys.argv[0], run_name='__main__')\" \"$@\"\n")
        os.chmod(wrapper, os.stat(wrapper).st_mode | stat.S_IXUSR)
        out = os.path.join(self.tmp, "nompl")
        r = cli_support.run_cli("sweep", cli_support.SWEEP_SCENARIO, "--out", out,
                                "--python", wrapper, "--set", "sweep.samples=2",
                                "--formats", "png")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("2 samples flown", r.stdout)
        self.assertIn("figures skipped", r.stderr)
        self.assertIn("cannot import matplotlib", r.stderr)
        self.assertIn("apt-get install python3-matplotlib", r.stderr)
        # The page needs numpy only: it is written, the figures are not.
        self.assertIn("report.md written without figures", r.stderr)
        self.assertTrue(os.path.isfile(os.path.join(out, "report.html")))
        self.assertFalse(os.path.exists(os.path.join(out, "figures")))
        self.assertTrue(os.path.isfile(os.path.join(out, "summary.json")))


@cli_support.requires_cli
class MalformedSweepTest(cli_support.SweptOnce, unittest.TestCase):
    """A real sweep folder, then broken one way per test: exit 2 naming file and field."""

    sweep_args = ("-q", "--no-plot")

    def setUp(self):
        self.out = tempfile.mkdtemp(dir=self.tmp)
        for name in ("samples.csv", "summary.json", "sweep.json"):
            shutil.copy(os.path.join(self.a, name), self.out)

    def edit_samples(self, edit):
        path = os.path.join(self.out, "samples.csv")
        with open(path, encoding="ascii", newline="") as f:
            rows = list(csv.reader(f))
        edit(rows)
        with open(path, "w", encoding="ascii", newline="") as f:
            csv.writer(f, lineterminator="\n").writerows(rows)

    def edit_summary(self, edit):
        path = os.path.join(self.out, "summary.json")
        summary = read_summary(self.out)
        edit(summary)
        with open(path, "w", encoding="utf-8") as f:
            json.dump(summary, f)

    def assert_input_error(self, *fragments):
        r = plotcheck.run_plot(self.out)
        self.assertEqual(r.returncode, 2, r.stderr)
        for fragment in fragments:
            self.assertIn(fragment, r.stderr)
        for name in ("figures", "report.md", "report.html"):
            self.assertFalse(os.path.exists(os.path.join(self.out, name)), "nothing written")
        return r

    def test_good_copy_plots(self):
        r = plotcheck.run_plot(self.out, "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stdout, "")

    def test_missing_column(self):
        def drop(rows):
            j = rows[0].index("asosmc.whole.x.rmse")
            for row in rows:
                del row[j]
        self.edit_samples(drop)
        self.assert_input_error(os.path.join(self.out, "samples.csv"),
                                "missing column(s) asosmc.whole.x.rmse")

    def test_bad_number(self):
        def corrupt(rows):
            j = rows[0].index("sosmc.whole.roll.rmse")
            k = next(i for i, row in enumerate(rows) if row[rows[0].index("sosmc.status")]
                     == "completed")
            rows[k][j] = "1.2.3"
            self.line = k + 1
        self.edit_samples(corrupt)
        self.assert_input_error("samples.csv: line ", f"line {self.line}, column "
                                "sosmc.whole.roll.rmse = '1.2.3'", "expected a number")

    def test_value_of_a_diverged_run(self):
        def corrupt(rows):
            j = rows[0].index("csmc.whole.x.rmse")
            k = next(i for i, row in enumerate(rows) if row[rows[0].index("csmc.status")]
                     == "diverged")
            rows[k][j] = "0.5"
        self.edit_samples(corrupt)
        self.assert_input_error("column csmc.whole.x.rmse = '0.5'", "the run diverged")

    def test_bad_status(self):
        def corrupt(rows):
            rows[3][rows[0].index("sosmc.status")] = "exploded"
        self.edit_samples(corrupt)
        self.assert_input_error("line 4, column sosmc.status = 'exploded'")

    def test_bad_summary_field(self):
        self.edit_summary(lambda s: s["controllers"][1].update(completed="many"))
        self.assert_input_error("summary.json: controllers[1].completed = \"many\"",
                                "expected a count")

    def test_summary_of_another_sweep(self):
        def shift(s):
            s["controllers"][2]["metrics"]["whole.x.rmse"]["median"] *= 1.01
        self.edit_summary(shift)
        self.assert_input_error("summary.json: controllers[2] (asosmc).metrics.whole.x.rmse."
                                "median = ", "but samples.csv gives")

    def test_missing_summary(self):
        os.remove(os.path.join(self.out, "summary.json"))
        self.assert_input_error("summary.json: file not found", "quadsmc sweep")

    def test_zoom_is_for_runs(self):
        r = plotcheck.run_plot(self.out, "--zoom", "1,2")
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--zoom = '1,2'", r.stderr)

    def test_plot_command_passes_exit_code_2(self):
        os.remove(os.path.join(self.out, "summary.json"))
        r = cli_support.run_cli("plot", self.out)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("summary.json: file not found", r.stderr)


PROGRESS = re.compile(r"\rsweep: (\d+)/(\d+) samples \((\d+) resumed\), (\d+\.\d) samples/s, "
                      r"ETA (\d+m\d\ds|\d+h\d\dm|\?)   ")


def run_on_terminal(args: list, timeout: float = 120.0) -> tuple:
    """Runs the CLI with stdout and stderr on a pseudo-terminal; returns (exit code, output)."""
    master, slave = pty.openpty()
    proc = subprocess.Popen([cli_support.CLI, *args], stdin=subprocess.DEVNULL, stdout=slave,
                            stderr=slave, close_fds=True)
    os.close(slave)
    chunks = []
    try:
        while True:
            ready, _, _ = select.select([master], [], [], timeout)
            if not ready:
                proc.kill()
                raise AssertionError("no output from the CLI for a while")
            try:
                data = os.read(master, 65536)
            except OSError:  # EIO: the child closed the terminal
                break
            if not data:
                break
            chunks.append(data)
    finally:
        os.close(master)
    return proc.wait(timeout=timeout), b"".join(chunks).decode("utf-8", "replace")


@cli_support.requires_cli
class ProgressLineTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="quadsmc_plot_progress_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def args(self, name: str) -> list:
        return ["sweep", cli_support.SWEEP_SCENARIO, "--out", os.path.join(self.tmp, name),
                "--no-plot", "--threads", "2"]

    def test_on_a_terminal_a_progress_line_counts_to_the_end(self):
        code, text = run_on_terminal(self.args("tty"))
        self.assertEqual(code, 0, text)
        lines = PROGRESS.findall(text.replace("\r\n", "\n"))
        self.assertTrue(lines, text)
        done = [int(m[0]) for m in lines]
        self.assertEqual(done, sorted(done))  # redrawn in place, counting up
        self.assertEqual(lines[-1][:3], (str(SAMPLES), str(SAMPLES), "0"))
        self.assertEqual(lines[-1][4], "0m00s")  # nothing left at the end
        for m in lines:
            self.assertEqual(int(m[1]), SAMPLES)
            self.assertGreaterEqual(float(m[3]), 0.0)
        # The table starts on a fresh line after the progress line.
        self.assertRegex(text, r"ETA 0m00s   \r?\n")

    def test_a_resumed_sweep_counts_the_resumed_samples(self):
        cli_support.run_cli_ok(*self.args("resume"), "-q")
        code, text = run_on_terminal(self.args("resume"))
        self.assertEqual(code, 0, text)
        lines = PROGRESS.findall(text)
        self.assertTrue(lines, text)
        self.assertEqual(lines[-1][:3], (str(SAMPLES), str(SAMPLES), str(SAMPLES)))

    def test_absent_when_not_on_a_terminal(self):
        r = cli_support.run_cli(*self.args("pipe"))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("samples/s, ETA", r.stderr + r.stdout)
        self.assertNotIn("\r", r.stderr + r.stdout)
        self.assertIn("16 samples flown", r.stdout)

    def test_absent_with_quiet_on_a_terminal(self):
        code, text = run_on_terminal([*self.args("quiet"), "-q"])
        self.assertEqual(code, 0, text)
        self.assertEqual(text, "")


class SweepHelpersTest(unittest.TestCase):
    """Pure helpers of sweep_figures on hand-made values."""

    def test_quantile7(self):
        import numpy as np
        import sweep_figures

        self.assertEqual(sweep_figures.quantile7(np.array([1.0, 2.0]), 0.5), 1.5)
        self.assertAlmostEqual(sweep_figures.quantile7(np.array([10.0, 20.0, 30.0]), 0.95),
                               29.0)
        self.assertEqual(sweep_figures.quantile7(np.array([4.0]), 0.05), 4.0)
        self.assertIsNone(sweep_figures.quantile7(np.array([]), 0.5))

    def test_log_scale_only_for_a_wide_spread(self):
        self.assertEqual(sweep_figures_scale([1.0, 2.0, 20.0]), "linear")
        self.assertEqual(sweep_figures_scale([0.01, 2.0, 20.0]), "log")
        self.assertEqual(sweep_figures_scale([0.0, 2.0, 200.0]), "linear")  # a zero: no log

    def test_metric_units(self):
        import sweep_figures

        self.assertEqual(sweep_figures.metric_unit("whole.x.rmse"), "m")
        self.assertEqual(sweep_figures.metric_unit("after_disturbance.roll.itae"), "rad s²")
        self.assertEqual(sweep_figures.metric_unit("whole.u4.effort"), "N² m² s")
        self.assertEqual(sweep_figures.metric_unit("z_step.overshoot_percent"), "%")

    def test_folder_kind(self):
        import outdir_io

        with tempfile.TemporaryDirectory() as d:
            self.assertFalse(outdir_io.is_sweep_folder(d))
            open(os.path.join(d, "summary.json"), "w").close()
            self.assertTrue(outdir_io.is_sweep_folder(d))
            open(os.path.join(d, "metrics.json"), "w").close()
            self.assertFalse(outdir_io.is_sweep_folder(d))


def sweep_figures_scale(values: list) -> str:
    """The y scale distribution_panel picks for one controller's values."""
    import matplotlib.pyplot as plt
    import numpy as np
    import outdir_io
    import plot_style
    import sweep_figures

    n = len(values)
    samples = outdir_io.SweepSamples("x", np.arange(n), {"c": np.ones(n, dtype=bool)},
                                     {"c": ["none"] * n},
                                     {("c", "whole.x.rmse"): np.array(values)})
    stats = {"median": values[n // 2], "p5": values[0], "p95": values[-1],
             "median_ci95": [values[0], values[-1]]}
    summary = {"controllers": [{"name": "c", "metrics": {"whole.x.rmse": stats}}]}
    data = sweep_figures.SweepData(summary, samples, ["c"], ["whole.x.rmse"],
                                   plot_style.assign_styles([("c", "c")]))
    fig, ax = plt.subplots()
    try:
        sweep_figures.distribution_panel(ax, data, "whole.x.rmse")
        return ax.get_yscale()
    finally:
        plt.close(fig)


if __name__ == "__main__":
    unittest.main()
