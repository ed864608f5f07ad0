"""Properties of the plotting helpers: decimation, spectra, SVG ids, styles, options, loading."""

from __future__ import annotations

import math
import os
import shutil
import sys
import tempfile
import unittest

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "plot"))
sys.path.insert(0, HERE)

import figures  # noqa: E402
import fixture  # noqa: E402
import outdir_io  # noqa: E402
import plot_style  # noqa: E402
import quadsmc_plot  # noqa: E402
import spec_options  # noqa: E402
import window_metrics  # noqa: E402


class EnvelopeTest(unittest.TestCase):
    def test_short_lines_are_untouched(self):
        t = np.arange(100.0)
        tt, yy = figures.envelope(t, np.sin(t), max_points=100)
        self.assertIs(tt, t)

    def test_keeps_extremes_and_order(self):
        rng = np.random.default_rng(7)
        t = np.arange(12001) * 0.005
        y = np.sin(t) + 1e-3 * np.sign(np.sin(2 * math.pi * 100 * t + 0.3)) + \
            1e-4 * rng.standard_normal(t.size)
        tt, yy = figures.envelope(t, y, max_points=4000)
        self.assertLessEqual(tt.size, 4000)
        self.assertTrue(np.all(np.diff(tt) > 0))
        self.assertEqual(yy.max(), y.max())
        self.assertEqual(yy.min(), y.min())
        # Every kept point is a sample of the original line.
        idx = np.searchsorted(t, tt)
        np.testing.assert_array_equal(y[idx], yy)
        # The band of the chattering is kept: in every bin the drawn span equals the true one.
        bins = np.linspace(0, t.size, 2001).astype(int)
        for a, b in zip(bins[:-1:97], bins[1::97]):
            sel = (tt >= t[a]) & (tt <= t[b - 1])
            self.assertEqual(yy[sel].max(), y[a:b].max())

    def test_non_finite_values_survive(self):
        t = np.arange(10000.0)
        y = np.sin(t / 100)
        y[5000:] = np.inf
        tt, yy = figures.envelope(t, y, max_points=1000)
        self.assertTrue(np.isinf(yy).any())
        self.assertTrue(np.isnan(figures.finite(yy)).any())


class SpectrumTest(unittest.TestCase):
    def test_peak_at_the_tone(self):
        dt = 0.005
        t = np.arange(12001) * dt
        y = 0.3 * np.sin(2 * math.pi * 40.0 * t) + 2.0
        f, p = figures.power_spectrum(t, y)
        self.assertAlmostEqual(f[np.argmax(p)], 40.0, delta=200.0 / 1024)

    def test_parseval(self):
        # White noise: integral of the one-sided PSD equals the variance (Welch, within 5 %).
        dt = 0.005
        rng = np.random.default_rng(3)
        y = rng.standard_normal(40960)
        t = np.arange(y.size) * dt
        f, p = figures.power_spectrum(t, y)
        df = f[1] - f[0]
        # Without DC and Nyquist bins the sum misses about 1/512 of the power.
        self.assertAlmostEqual(float(np.sum(p) * df) / float(np.var(y)), 1.0, delta=0.05)

    def test_too_short(self):
        self.assertIsNone(figures.power_spectrum(np.arange(5.0), np.ones(5)))


class WindowMetricsTest(unittest.TestCase):
    def series(self, u, dt=0.005, n=1001):
        t = np.arange(n) * dt
        return {"t": t, "u1": u(t), "u2": u(t), "u3": u(t), "u4": u(t)}

    def test_total_variation_rate(self):
        # A triangle wave of amplitude 1 at 1 Hz travels 4 per second.
        tri = self.series(lambda t: 2 * np.abs(2 * ((t + 0.25) % 1.0) - 1) - 1)
        m = window_metrics.input_metrics(tri, 1.0, 4.0, 10.0)
        self.assertEqual(m["u2"]["samples"], 600)
        self.assertAlmostEqual(m["u2"]["total_variation_rate"], 4.0, delta=0.05)

    def test_hf_share_of_tones(self):
        slow = window_metrics.input_metrics(self.series(lambda t: np.sin(2 * np.pi * t)),
                                            0.0, 4.0, 10.0)
        fast = window_metrics.input_metrics(self.series(lambda t: np.sin(2 * np.pi * 50 * t)),
                                            0.0, 4.0, 10.0)
        self.assertLess(slow["u3"]["hf_power_share"], 0.01)
        self.assertGreater(fast["u3"]["hf_power_share"], 0.99)

    def test_window_not_covered(self):
        s = self.series(np.sin)  # 0..5 s
        self.assertIsNone(window_metrics.input_metrics(s, 4.0, 6.0, 10.0))
        self.assertIsNotNone(window_metrics.input_metrics(s, 3.0, 5.0, 10.0))


class SvgIdTest(unittest.TestCase):
    def test_ids_renumbered_consistently(self):
        text = ('<clipPath id="p1a2b3c4d5e"/><use xlink:href="#m0123456789"/>'
                '<path id="m0123456789"/><g clip-path="url(#p1a2b3c4d5e)"/>')
        out = figures.canonical_svg_ids(text)
        self.assertEqual(out, '<clipPath id="p0000000000"/><use xlink:href="#m0000000001"/>'
                              '<path id="m0000000001"/><g clip-path="url(#p0000000000)"/>')

    def test_same_drawing_different_hashes_same_output(self):
        a = '<g id="pabcdefabcd"/><g id="p0123456789"/>#pabcdefabcd'
        b = '<g id="p9999999999"/><g id="paaaaaaaaaa"/>#p9999999999'
        self.assertEqual(figures.canonical_svg_ids(a), figures.canonical_svg_ids(b))


class StyleTest(unittest.TestCase):
    def test_laws_keep_their_style_whatever_the_order(self):
        a = plot_style.assign_styles([("asosmc", "asosmc"), ("csmc", "csmc")])
        b = plot_style.assign_styles([("csmc", "csmc"), ("sosmc", "sosmc"), ("asosmc", "asosmc")])
        self.assertEqual(a["asosmc"], b["asosmc"])
        self.assertEqual(a["csmc"], b["csmc"])
        self.assertEqual(len({s.color for s in b.values()}), 3)

    def test_extra_controllers_take_the_next_styles(self):
        styles = plot_style.assign_styles([("my-asosmc", "asosmc"), ("asosmc", "asosmc"),
                                           ("tuned", "sosmc"), ("sosmc", "sosmc")])
        self.assertEqual(styles["asosmc"], plot_style.LAW_STYLES["asosmc"])
        self.assertEqual(styles["sosmc"], plot_style.LAW_STYLES["sosmc"])
        self.assertEqual(styles["my-asosmc"], plot_style.EXTRA_STYLES[0])
        self.assertEqual(styles["tuned"], plot_style.EXTRA_STYLES[1])

    def test_unnamed_law_run_takes_the_law_style(self):
        styles = plot_style.assign_styles([("fast", "asosmc")])
        self.assertEqual(styles["fast"], plot_style.LAW_STYLES["asosmc"])


class SpecOptionsTest(unittest.TestCase):
    def rows(self, options):
        rows, unmatched = spec_options.classify(options)
        return {r.item.number: r for r in rows}, unmatched

    def test_literal_and_default(self):
        rows, _ = self.rows({"model.gravity": "paper-literal"})
        self.assertEqual(rows[1].relation, spec_options.LITERAL)
        rows, _ = self.rows({"model.gravity": "z-up"})
        self.assertEqual(rows[1].relation, spec_options.DIFFERS)
        self.assertEqual(rows[1].in_force, (("model.gravity", "z-up"),))

    def test_per_controller_keys_are_grouped(self):
        rows, _ = self.rows({"controllers.a.error_term": "rate-error",
                             "controllers.b.error_term": "rate-error",
                             "controllers.c.error_term": "paper-literal"})
        self.assertEqual(rows[6].relation, spec_options.DIFFERS)
        self.assertEqual(rows[6].in_force,
                         (("controllers.*.error_term", "rate-error (a, b)"),
                          ("controllers.c.error_term", "paper-literal")))
        rows, _ = self.rows({"controllers.c.error_term": "paper-literal"})
        self.assertEqual(rows[6].relation, spec_options.LITERAL)

    def test_silent_items_unless_a_value_departs_from_the_paper(self):
        rows, _ = self.rows({"reference.kind": "paper", "reference.angular_frequency": 0.5})
        self.assertEqual(rows[18].relation, spec_options.SILENT)
        rows, _ = self.rows({"reference.kind": "figure-eight"})
        self.assertEqual(rows[18].relation, spec_options.DIFFERS)

    def test_numbers_and_booleans(self):
        rows, _ = self.rows({"simulation.integrator": "ode3", "simulation.step": 0.005,
                             "simulation.duration": 60})
        self.assertEqual(rows[21].relation, spec_options.LITERAL)
        rows, _ = self.rows({"simulation.step": 0.001})
        self.assertEqual(rows[21].relation, spec_options.DIFFERS)
        rows, _ = self.rows({"controllers.a.guards.enabled": True})
        self.assertEqual(rows[25].relation, spec_options.DIFFERS)
        rows, _ = self.rows({"controllers.a.guards.enabled": False})
        self.assertEqual(rows[25].relation, spec_options.LITERAL)
        rows, _ = self.rows({"plant.differs_from_vehicle": 0})  # 0 is not False here
        self.assertEqual(rows[26].relation, spec_options.DIFFERS)

    def test_unknown_and_unmatched(self):
        rows, unmatched = self.rows({"metrics.hf_cutoff_hz": 10.0})
        self.assertEqual(rows[1].relation, spec_options.UNKNOWN)
        self.assertEqual(unmatched, [("metrics.hf_cutoff_hz", "10.0")])

    def test_not_a_dict(self):
        rows, unmatched = self.rows(None)
        self.assertTrue(all(r.relation == spec_options.UNKNOWN for r in rows.values()))
        self.assertEqual(unmatched, [])


class EntryPointHelpersTest(unittest.TestCase):
    def test_default_zoom(self):
        self.assertEqual(quadsmc_plot.default_zoom(30.0, 60.0), (30.0, 32.0))
        self.assertEqual(quadsmc_plot.default_zoom(None, 60.0), (30.0, 32.0))
        self.assertEqual(quadsmc_plot.default_zoom(3.0, 6.0), (3.0, 5.0))
        self.assertEqual(quadsmc_plot.default_zoom(None, 10.0), (9.0, 10.0))

    def test_formats(self):
        self.assertEqual(quadsmc_plot.parse_formats("svg,png,svg"), ("png", "svg"))
        with self.assertRaises(quadsmc_plot.UsageError):
            quadsmc_plot.parse_formats("")

    def test_hf_cutoff_from_manifest(self):
        self.assertEqual(quadsmc_plot.hf_cutoff({"options": {"metrics.hf_cutoff_hz": 20}}), 20)
        self.assertEqual(quadsmc_plot.hf_cutoff({}), quadsmc_plot.DEFAULT_HF_CUTOFF_HZ)


class RenderTest(unittest.TestCase):
    """Figures drawn in memory from a fixture, one run diverged: labels and panels."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="quadsmc_plot_")
        metrics = fixture.make_outdir(cls.tmp, duration=4.0, onset=2.0, diverge=("csmc", 3.0),
                                      manifest=False)
        styles = plot_style.assign_styles([(r["controller"], r["law"]) for r in metrics["runs"]])
        runs = [figures.RunData(r["controller"], r["law"], r["status"],
                                (r["divergence"] or {}).get("time"), styles[r["controller"]],
                                outdir_io.load_series(os.path.join(cls.tmp,
                                                                   f"{r['controller']}.csv")), r)
                for r in metrics["runs"]]
        windows = {r["controller"]: {w["name"]: w for w in r["windows"]} for r in metrics["runs"]}
        cls.plot = figures.Plot(runs, 2.0, (2.0, 3.0), 10.0, 4.0, windows)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)

    def render(self, name):
        import matplotlib.pyplot as plt

        entry = next(e for e in figures.FIGURES if e.name == name)
        with plt.rc_context(plot_style.rc_params()):
            fig = figures.render(entry, self.plot)
            fig.canvas.draw()
        self.addCleanup(plt.close, fig)
        return fig

    def test_bottom_row_of_time_figures_has_time_label(self):
        columns = {"fig4_states": 2, "fig5_attitude_errors": 1, "fig6_inputs": 2,
                   "sliding_variables": 2, "asosmc_mu": 2}
        for name, count in columns.items():
            fig = self.render(name)
            labelled = [ax for ax in fig.axes if ax.get_xlabel() == "t [s]"]
            self.assertEqual(len(labelled), count, name)
            for ax in labelled:  # drawn inside the figure, not cut off
                box = ax.xaxis.label.get_window_extent()
                self.assertGreater(box.y0, 0.0, name)
                self.assertGreater(box.height, 0.0, name)

    def test_labels_stay_inside_the_figure_and_off_other_panels(self):
        # The grids have fixed margins (no layout engine): every tick label, axis label, title
        # and scale factor must still fit, and none may cross another panel or its labels.
        def boxes(ax):
            texts = [ax.title, ax._left_title, ax.xaxis.label, ax.yaxis.label,
                     ax.yaxis.get_offset_text(), ax.xaxis.get_offset_text()]
            out = [(t.get_text(), t.get_window_extent()) for t in texts
                   if t.get_visible() and t.get_text()]
            # Tick labels of the ticks drawn: those inside the axes' span (matplotlib also keeps
            # the ticks just beyond the view, undrawn).
            panel = ax.get_window_extent()
            for labels, k in ((ax.get_xticklabels(), 0), (ax.get_yticklabels(), 1)):
                for t in labels:
                    box = t.get_window_extent()
                    middle = (box.x0 + box.x1) / 2 if k == 0 else (box.y0 + box.y1) / 2
                    lo, hi = (panel.x0, panel.x1) if k == 0 else (panel.y0, panel.y1)
                    if t.get_visible() and t.get_text() and lo - 0.5 <= middle <= hi + 0.5:
                        out.append((t.get_text(), box))
            return out

        for name in figures.DRAW:
            if name == "fig3_trajectory_3d":  # one 3-D axes in a fixed box, its own margins
                continue
            fig = self.render(name)
            width, height = fig.canvas.get_width_height()
            panels = [ax for ax in fig.axes if ax.axison]
            legends = [legend.get_window_extent() for legend in fig.legends]
            self.assertEqual(len(legends), 1, name)
            labels = {id(ax): boxes(ax) for ax in panels}
            for ax in panels:
                where = f"{name}: {ax.get_title(loc='left')}"
                for text, box in labels[id(ax)]:
                    self.assertTrue(box.x0 >= 0 and box.y0 >= 0 and box.x1 <= width
                                    and box.y1 <= height, f"{where}: {text!r} leaves the figure")
                    for legend in legends:
                        self.assertFalse(box.overlaps(legend), f"{where}: {text!r} under the legend")
                    for other in panels:
                        if other is ax:
                            continue
                        self.assertFalse(box.overlaps(other.get_window_extent()),
                                         f"{where}: {text!r} over {other.get_title(loc='left')}")
                        for other_text, other_box in labels[id(other)]:
                            self.assertFalse(box.overlaps(other_box),
                                             f"{where}: {text!r} over {other_text!r}")
                # The title clears the panel's own scale factor (1e-3) when it has one.
                offset = ax.yaxis.get_offset_text()
                if offset.get_text():
                    self.assertFalse(offset.get_window_extent().overlaps(
                        ax._left_title.get_window_extent()), f"{where}: title over {offset}")

    def test_ticks_kept_to_the_view_change_no_pixel(self):
        # only_ticks_in_view saves matplotlib the ticks it would make and never draw: the
        # pictures with and without it are the same, pixel for pixel.
        from unittest import mock

        import numpy as np

        def pixels(name):
            fig = self.render(name)
            fig.set_dpi(plot_style.PNG_DPI)
            fig.canvas.draw()
            ticks = sum(len(axis.majorTicks) + len(axis.minorTicks)
                        for ax in fig.axes for axis in (ax.xaxis, ax.yaxis))
            return np.asarray(fig.canvas.buffer_rgba()).copy(), ticks

        for name in ("fig6_inputs", "input_spectra"):  # linear and shared axes; log axes
            kept, few = pixels(name)
            with mock.patch.object(figures, "only_ticks_in_view", lambda fig: None):
                every, many = pixels(name)
            self.assertEqual(kept.shape, every.shape, name)
            self.assertTrue(np.array_equal(kept, every), name)
            self.assertLess(few, many, name)

    def test_every_panel_has_units(self):
        for name in ("fig4_states", "fig5_attitude_errors", "fig6_inputs", "sliding_variables",
                     "input_spectra", "metrics_chart"):
            fig = self.render(name)
            panels = [ax for ax in fig.axes if ax.axison]
            self.assertTrue(panels, name)
            for ax in panels:
                self.assertRegex(ax.get_ylabel(), r"\[.+\]", f"{name}: {ax.get_title(loc='left')}")

    def test_fig6_zoom_column_spans_the_zoom(self):
        fig = self.render("fig6_inputs")
        zoomed = [ax for ax in fig.axes if ax.get_title(loc="left").endswith(", 2-3 s")]
        self.assertEqual(len(zoomed), 4)
        for ax in zoomed:
            self.assertEqual(ax.get_xlim(), (2.0, 3.0))

    def test_diverged_run_is_labelled_and_marked(self):
        fig = self.render("fig4_states")
        texts = [t.get_text() for t in fig.legends[0].get_texts()]
        self.assertIn("csmc (diverged at 3 s)", texts)
        self.assertIn("divergence", texts)


class LoadSeriesTest(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="quadsmc_plot_")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def test_round_trip_full_precision(self):
        fixture.make_outdir(self.tmp, duration=1.0, onset=None)
        series = outdir_io.load_series(os.path.join(self.tmp, "asosmc.csv"))
        expected = fixture.signals("asosmc", 1.0, 0.005, None)
        self.assertEqual(list(series)[:3], ["t", "x", "y"])
        for name in ("t", "x", "u2", "mu2_6"):
            np.testing.assert_array_equal(series[name], expected[name])  # %.17g round-trips

    def test_header_only(self):
        path = os.path.join(self.tmp, "a.csv")
        with open(path, "w", encoding="ascii") as f:
            f.write(",".join(outdir_io.CSV_COLUMNS) + "\n")
        series = outdir_io.load_series(path)
        self.assertEqual(series["t"].size, 0)

    def test_large_csv_loads_fast(self):
        import time

        fixture.make_outdir(self.tmp, duration=60.0, onset=30.0,
                            controllers=(("asosmc", "asosmc"),), manifest=False)
        start = time.perf_counter()
        series = outdir_io.load_series(os.path.join(self.tmp, "asosmc.csv"))
        elapsed = time.perf_counter() - start
        self.assertEqual(series["t"].size, 12001)
        self.assertLess(elapsed, 5.0)  # about 0.3 s here; generous for a loaded CI machine


if __name__ == "__main__":
    unittest.main()
