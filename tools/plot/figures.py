"""The figures of a quadsmc run (paper Figs. 3-6 and four more), drawn with matplotlib (Agg).

Each figure function takes a Figure and a Plot (the loaded runs) and draws into it; FIGURES
lists them with their size. write_figures saves every figure in every requested format with
no timestamps, so two renders of the same output folder are byte-identical.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import re
from dataclasses import dataclass, field

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.backends.backend_agg import FigureCanvasAgg  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.ticker import Locator, LogLocator, MaxNLocator, NullLocator  # noqa: E402

import claims  # noqa: E402
import decimate  # noqa: E402
import figure_catalog  # noqa: E402
import outdir_io  # noqa: E402
import plot_style  # noqa: E402

# Full-time panels draw at most this many points per line: longer lines are reduced to the
# minimum and maximum of each of MAX_POINTS / 2 bins, which keeps the envelope (and so any
# chattering band) exactly while bounding file size. Zoomed panels draw every sample.
MAX_POINTS = 4000
# Lines of a diverged run are clipped to the completed runs' range plus this share of it.
CLIP_MARGIN = 0.15
# Above this span [decades] a logarithmic axis keeps two minor ticks per decade (where matplotlib
# labels none of them anyway).
LOG_MINOR_DECADES = 2.0
# Welch spectrum: segment length (samples, at most) and overlap.
PSD_SEGMENT = 1024

AXIS_LABELS = {
    "x": "x [m]", "y": "y [m]", "z": "z [m]",
    "phi": "roll φ [rad]", "theta": "pitch θ [rad]", "psi": "yaw ψ [rad]",
}
REFERENCE_COLUMN = {"x": "x_ref", "y": "y_ref", "z": "z_ref",
                    "phi": "phi_des", "theta": "theta_des", "psi": "psi_des"}
INPUT_LABELS = {"u1": "u1 [N]", "u2": "u2 [N]", "u3": "u3 [N]", "u4": "u4 [N m]"}
CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")
SLIDING_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")
PANEL = "abcdefghijkl"


@dataclass
class RunData:
    name: str
    law: str
    status: str
    divergence_time: float | None
    style: plot_style.LineStyle
    series: dict | None  # column -> array; None when the CSV is absent
    record: dict = field(default_factory=dict)  # the run's entry of metrics.json

    @property
    def diverged(self) -> bool:
        return self.status != "completed"

    @property
    def label(self) -> str:
        if not self.diverged:
            return self.name
        if self.divergence_time is None:
            return f"{self.name} (diverged)"
        return f"{self.name} (diverged at {self.divergence_time:.4g} s)"


@dataclass
class Plot:
    runs: list
    onset: float | None
    zoom: tuple  # (t0, t1) [s] of fig6's zoomed column
    hf_cutoff_hz: float
    duration: float | None
    windows: dict = field(default_factory=dict)  # run name -> {window name: window}

    @property
    def with_data(self) -> list:
        return [r for r in self.runs if r.series is not None and r.series["t"].size > 0]


# ---------------------------------------------------------------------------------------------
# Helpers


# Fixed margins and gaps of the figure grids [in]: room for the tick labels and axis label on the
# left of each column, the tick labels and title between rows, the time label under the last row;
# the legend is a band of its own across the top. Fixed boxes instead of constrained layout:
# constrained layout measures every tick label's box and draws each figure twice, most of a
# figure's time; these fit the labels of every figure (tests/plot/test_figures.py checks that no
# label leaves the figure or crosses another panel).
MARGIN_LEFT_IN, MARGIN_RIGHT_IN, MARGIN_BOTTOM_IN = 0.62, 0.12, 0.40
GAP_WIDTH_IN, GAP_HEIGHT_IN = 0.78, 0.42
LEGEND_ROW_IN, LEGEND_PAD_IN = 0.15, 0.06  # a row of legend entries; the band's padding
LEGEND_GAP_IN = 0.24  # between the legend band and the first row's titles
TITLE_OVER_OFFSET_PT = 8.0  # a title raised over its y axis' scale factor: one line of text


def fixed_grid(fig, nrows: int, ncols: int, legend_entries: int, height_ratios=None,
               width_ratios=None, bottom_in: float = MARGIN_BOTTOM_IN,
               gap_height_in: float = GAP_HEIGHT_IN):
    """(legend band rectangle, GridSpec of the panels) with margins and gaps fixed in inches;
    the band is as tall as the legend's rows (legend_columns per row)."""
    width, height = fig.get_size_inches()
    rows = math.ceil(legend_entries / max(legend_columns(fig, legend_entries), 1))
    legend_in = LEGEND_PAD_IN + LEGEND_ROW_IN * rows
    top_in = legend_in + LEGEND_GAP_IN
    inner_w = width - MARGIN_LEFT_IN - MARGIN_RIGHT_IN
    inner_h = height - top_in - bottom_in
    # GridSpec's spaces are fractions of the mean cell: the gap over the mean cell size.
    cell_w = (inner_w - GAP_WIDTH_IN * (ncols - 1)) / ncols
    cell_h = (inner_h - gap_height_in * (nrows - 1)) / nrows
    gs = fig.add_gridspec(nrows, ncols, height_ratios=height_ratios, width_ratios=width_ratios,
                          left=MARGIN_LEFT_IN / width, right=1.0 - MARGIN_RIGHT_IN / width,
                          bottom=bottom_in / height, top=1.0 - top_in / height,
                          wspace=GAP_WIDTH_IN / cell_w, hspace=gap_height_in / cell_h)
    return (0.0, 1.0 - legend_in / height, 1.0, legend_in / height), gs


def finite(y: np.ndarray) -> np.ndarray:
    """y with inf replaced by nan (matplotlib leaves gaps at nan)."""
    return np.where(np.isfinite(y), y, np.nan)


def envelope(t: np.ndarray, y: np.ndarray, max_points: int = MAX_POINTS):
    """(t, y) reduced to the min and max of each bin, in time order, when longer than max_points.

    Each bin contributes its minimum and its maximum sample (in the order they occur), so the
    drawn band of a chattering signal and every extremum are exact. A bin with no finite sample
    keeps its first one, so matplotlib breaks the line there.
    """
    n = t.size
    if n <= max_points:
        return t, y
    edges = np.unique(np.linspace(0, n, max_points // 2 + 1).astype(np.int64))
    first, second, empty = decimate.minmax_indices(y, edges)
    first = np.where(empty, edges[:-1], first)
    idx = np.unique(np.concatenate((first, second[~empty])))
    return t[idx], y[idx]


def draw_run(ax, run: RunData, t, y, zoom=None, **extra):
    """One run's line in its style; a cross at its last sample when it diverged."""
    if zoom is not None:
        keep = (t >= zoom[0]) & (t <= zoom[1])
        t, y = t[keep], y[keep]
    else:
        t, y = envelope(t, y)
    y = finite(y)
    kwargs = dict(run.style.kwargs(), label=run.label, **extra)
    ax.plot(t, y, **kwargs)
    if run.diverged and zoom is None and t.size:
        last = np.flatnonzero(np.isfinite(y))
        if last.size:
            k = last[-1]
            ax.plot([t[k]], [y[k]], marker="x", color=run.style.color, markersize=5,
                    markeredgewidth=1.2, linestyle="none")


def mark_onset(ax, onset):
    if onset is not None:
        ax.axvline(onset, color=plot_style.ONSET_COLOR, linewidth=0.8, dashes=(3.0, 2.0),
                   zorder=0.5)


def _range(values: list):
    data = [v[np.isfinite(v)] for v in values if v.size]
    data = [v for v in data if v.size]
    if not data:
        return None
    return min(float(v.min()) for v in data), max(float(v.max()) for v in data)


def clip_to_completed(ax, completed: list, diverged: list):
    """Limits the y-axis to the completed runs' range (and references) plus a margin, when a
    diverged run's values reach far beyond it (they would squash every other line).

    "Far" is more than one span of the completed range beyond either end of it.
    """
    kept = _range(completed)
    wild = _range(diverged)
    if kept is None or wild is None:
        return
    lo, hi = kept
    span = hi - lo
    if span <= 0.0:
        span = max(abs(hi), 1.0)
    if wild[0] >= lo - span and wild[1] <= hi + span:
        return
    ax.set_ylim(lo - CLIP_MARGIN * span, hi + CLIP_MARGIN * span)


def legend_handles(plot: Plot, reference: str | None, extra_handles=(), onset: bool = True,
                   divergence: bool = True) -> list:
    """The entries of a time figure's legend: the reference, the runs, onset and divergence."""
    handles = []
    if reference:
        handles.append(Line2D([], [], label=reference, **plot_style.REFERENCE_STYLE))
    for run in plot.runs:
        handles.append(Line2D([], [], label=run.label, linewidth=plot_style.LINE_WIDTH_PT * 1.4,
                              **run.style.kwargs()))
    if onset and plot.onset is not None:
        handles.append(Line2D([], [], color=plot_style.ONSET_COLOR, linewidth=0.8,
                              dashes=(3.0, 2.0), label=f"disturbance onset ({plot.onset:g} s)"))
    if divergence and any(r.diverged for r in plot.runs):
        handles.append(Line2D([], [], marker="x", color="#444444", linestyle="none",
                              label="divergence"))
    handles.extend(extra_handles)
    return handles


def legend_row(fig, rect, handles: list, **kwargs):
    """A figure legend centred in its band above the grid, so it never covers a panel (a figure
    legend, not an axes of its own: an axes costs its ticks and spines)."""
    return fig.legend(handles=handles, loc="center", bbox_to_anchor=rect,
                      bbox_transform=fig.transFigure, ncol=legend_columns(fig, len(handles)),
                      **({"handlelength": 3.0, "columnspacing": 1.5, "borderaxespad": 0.0}
                         | kwargs))


def legend_columns(fig, entries: int) -> int:
    """Two legend columns on a one-column (3.5 in) figure, four on a page-wide one."""
    return min(entries, 2 if fig.get_figwidth() < 5.0 else 4)


def time_axes(ax, plot: Plot, last_row: bool):
    if plot.duration is not None:
        ax.set_xlim(0.0, plot.duration)
    if last_row:
        ax.set_xlabel("t [s]")


def no_data(ax, text: str):
    ax.text(0.5, 0.5, text, transform=ax.transAxes, ha="center", va="center",
            color="#555555")
    ax.set_xticks([])
    ax.set_yticks([])


def column(run: RunData, name: str) -> np.ndarray:
    return run.series[name]


# ---------------------------------------------------------------------------------------------
# Figures


def fig3_trajectory_3d(fig, plot: Plot):
    """Paper Fig. 3: reference and flown paths in 3-D."""
    # Fixed placement, legend on top (a 3-D axes fills its box with its own margins).
    ax = fig.add_axes([0.0, 0.0, 0.92, 0.86], projection="3d")
    handles = [Line2D([], [], label="reference", **plot_style.REFERENCE_STYLE)]
    handles += [Line2D([], [], label=r.label, linewidth=1.3, **r.style.kwargs())
                for r in plot.runs]
    if any(r.diverged for r in plot.runs):
        handles.append(Line2D([], [], marker="x", color="#444444", linestyle="none",
                              label="last point in view"))
    fig.legend(handles=handles, loc="center", bbox_to_anchor=(0.02, 0.84, 0.96, 0.15),
               bbox_transform=fig.transFigure, ncol=legend_columns(fig, len(handles)),
               handlelength=3.0)
    runs = plot.with_data
    if not runs:
        ax.text2D(0.5, 0.5, "no time series", transform=ax.transAxes, ha="center")
        return

    def path(run, names):
        # One index set for the three coordinates: decimate by time, not per coordinate; the
        # last sample kept (where a diverged run stopped).
        t = column(run, "t")
        step = max(1, int(math.ceil(t.size / MAX_POINTS)))
        idx = np.arange(0, t.size, step)
        if idx[-1] != t.size - 1:
            idx = np.append(idx, t.size - 1)
        return [finite(column(run, c)[idx]) for c in names]

    # The reference of the longest run: a diverged run's stops early.
    ref = path(max(runs, key=lambda r: column(r, "t").size), ("x_ref", "y_ref", "z_ref"))
    paths = [(run, path(run, ("x", "y", "z"))) for run in runs]
    times = {run.name: path(run, ("t",))[0] for run in runs}
    # Box from the reference and the completed runs; a diverged run widens it unless it goes
    # far beyond (more than one span), in which case its points outside the box are hidden
    # (3-D axes do not clip lines) and a cross marks its last point inside.
    boxes = []
    for k in range(3):
        kept = _range([ref[k]] + [p[k] for r, p in paths if not r.diverged])
        wild = _range([p[k] for r, p in paths if r.diverged])
        lo, hi = kept if kept is not None else (wild if wild is not None else (0.0, 1.0))
        span = max(hi - lo, 0.5)
        if wild is not None and wild[0] >= lo - span and wild[1] <= hi + span:
            lo, hi = min(lo, wild[0]), max(hi, wild[1])
            span = max(hi - lo, 0.5)
        boxes.append((lo - 0.05 * span, hi + 0.05 * span))
    # Drawn in call order (not by depth), so the reference, drawn last, stays on top of the
    # laps that overlap it.
    ax.computed_zorder = False
    for run, xyz in paths:
        if run.diverged:
            inside = np.ones(xyz[0].size, dtype=bool)
            for v, (lo, hi) in zip(xyz, boxes):
                inside &= (v >= lo) & (v <= hi)
            xyz = [np.where(inside, v, np.nan) for v in xyz]
        ax.plot(*xyz, linewidth=0.7, alpha=0.85, **run.style.kwargs())
        ax.plot([xyz[0][0]], [xyz[1][0]], [xyz[2][0]], marker="o", markersize=3,
                color=run.style.color, linestyle="none")
        if run.diverged:
            seen = np.flatnonzero(np.isfinite(xyz[0]) & np.isfinite(xyz[1]) & np.isfinite(xyz[2]))
            if seen.size:
                k = seen[-1]
                ax.plot([xyz[0][k]], [xyz[1][k]], [xyz[2][k]], marker="x", markersize=6,
                        markeredgewidth=1.5, color=run.style.color, linestyle="none")
                where = ("diverged" if k == xyz[0].size - 1
                         else "leaves the box") + f" at t = {times[run.name][k]:.4g} s"
                ax.text(xyz[0][k], xyz[1][k], xyz[2][k], f"  {run.name} {where}",
                        color=run.style.color, fontsize=plot_style.FONT_SIZE_PT - 1)
    ax.plot(*ref, zorder=10, **{**plot_style.REFERENCE_STYLE, "linewidth": 1.4})
    for setter, box in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), boxes):
        setter(*box)
    ax.set_xlabel("x [m]", labelpad=-2)
    ax.set_ylabel("y [m]", labelpad=-2)
    ax.set_zlabel("z [m]", labelpad=-3)
    ax.tick_params(pad=-1)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(5))
    ax.view_init(elev=24, azim=-58)


def _state_grid(fig, plot: Plot, columns: list, labels: list, reference: str | None,
                ref_columns: dict | None, per_run_reference: tuple = ()):
    """Shared layout of fig4 / fig5 / sliding variables: a legend row, then 3 x 2 (or 3 x 1)."""
    ncols = 2 if len(columns) == 6 else 1
    nrows = math.ceil(len(columns) / ncols)
    handles = legend_handles(plot, reference)
    band, gs = fixed_grid(fig, nrows, ncols, len(handles))
    legend_row(fig, band, handles)
    runs = plot.with_data
    axes = []
    for k, (name, label) in enumerate(zip(columns, labels)):
        # Column-major order as in the paper: (a)-(c) position left, (d)-(f) attitude right.
        row, col = (k % nrows, k // nrows)
        ax = fig.add_subplot(gs[row, col], sharex=axes[0] if axes else None)
        axes.append(ax)
        ax.set_title(f"({PANEL[k]}) {label.split(' [')[0]}", loc="left")
        ax.set_ylabel(label)
        mark_onset(ax, plot.onset)
        keep = []
        if ref_columns and runs:
            # A reference shared by every run is drawn once, in black; a per-run one (the
            # desired attitude) in each run's colour.
            per_run = name in per_run_reference
            ref_runs = runs if per_run else runs[:1]
            for run in ref_runs:
                t = column(run, "t")
                y = column(run, ref_columns[name])
                tt, yy = envelope(t, y)
                style = dict(plot_style.REFERENCE_STYLE)
                if per_run and len(ref_runs) > 1:
                    style["color"] = run.style.color
                    style["linewidth"] = 0.6
                    style["alpha"] = 0.75
                ax.plot(tt, finite(yy), zorder=3, **style)
                if not run.diverged:
                    keep.append(y)
        wild = []
        for run in runs:
            if name not in run.series:  # a controller kind without this signal (pid: no s_i)
                continue
            y = column(run, name)
            draw_run(ax, run, column(run, "t"), y)
            (wild if run.diverged else keep).append(y)
        clip_to_completed(ax, keep, wild)
        time_axes(ax, plot, last_row=(row == nrows - 1))
        if not runs:
            no_data(ax, "no time series")
    return axes


def fig4_states(fig, plot: Plot):
    """Paper Fig. 4: x, y, z, roll, pitch, yaw against time with the reference."""
    names = ["x", "y", "z", "phi", "theta", "psi"]
    _state_grid(fig, plot, names, [AXIS_LABELS[n] for n in names],
                "reference (attitude: desired angle)", REFERENCE_COLUMN,
                per_run_reference=("phi", "theta", "psi"))


def fig5_attitude_errors(fig, plot: Plot):
    """Paper Fig. 5: roll, pitch and yaw errors (actual minus desired)."""
    names = ["e_phi", "e_theta", "e_psi"]
    labels = ["roll error e_φ [rad]", "pitch error e_θ [rad]", "yaw error e_ψ [rad]"]
    _state_grid(fig, plot, names, labels, None, None)


def sliding_variables(fig, plot: Plot):
    """s1..s6 (s = c e + e') against time."""
    names = [f"s{i}" for i in range(1, 7)]
    labels = [f"s{i} ({ch}) [{u}]" for i, ch, u in zip(range(1, 7), CHANNELS, SLIDING_UNITS)]
    _state_grid(fig, plot, names, labels, None, None)


def fig6_inputs(fig, plot: Plot):
    """Paper Fig. 6: u1..u4 against time, and the zoomed window where chattering shows."""
    zoom_handle = Patch(facecolor="#dddddd", edgecolor="none",
                        label=f"zoom {plot.zoom[0]:g}-{plot.zoom[1]:g} s")
    handles = legend_handles(plot, None, extra_handles=[zoom_handle])
    # Taller gaps: u4's scale factor (1e-3) sits above its panel, under the title.
    band, gs = fixed_grid(fig, 4, 2, len(handles), width_ratios=[1.6, 1.0], gap_height_in=0.54)
    legend_row(fig, band, handles)
    runs = plot.with_data
    full0 = zoom0 = None
    for k, u in enumerate(outdir_io.INPUTS):
        ax = fig.add_subplot(gs[k, 0], sharex=full0)
        az = fig.add_subplot(gs[k, 1], sharex=zoom0)
        full0, zoom0 = full0 or ax, zoom0 or az
        ax.set_title(f"({PANEL[2 * k]}) {u}", loc="left")
        az.set_title(f"({PANEL[2 * k + 1]}) {u}, {plot.zoom[0]:g}-{plot.zoom[1]:g} s",
                     loc="left")
        ax.set_ylabel(INPUT_LABELS[u])
        az.set_ylabel(INPUT_LABELS[u])
        ax.axvspan(plot.zoom[0], plot.zoom[1], color="#dddddd", zorder=0, linewidth=0)
        mark_onset(ax, plot.onset)
        full = ([], [])  # (completed, diverged)
        zoomed = ([], [])
        for run in runs:
            t, y = column(run, "t"), column(run, u)
            draw_run(ax, run, t, y)
            draw_run(az, run, t, y, zoom=plot.zoom)
            slot = 1 if run.diverged else 0
            full[slot].append(y)
            zoomed[slot].append(y[(t >= plot.zoom[0]) & (t <= plot.zoom[1])])
        clip_to_completed(ax, *full)
        clip_to_completed(az, *zoomed)
        time_axes(ax, plot, last_row=(k == 3))
        az.set_xlim(*plot.zoom)
        if k == 3:
            az.set_xlabel("t [s]")
        if not runs:
            no_data(ax, "no time series")


def asosmc_mu(fig, plot: Plot):
    """mu1 and mu2 of every ASOSMC run, per channel (docs/model.md §7)."""
    runs = [r for r in plot.with_data if r.law == "asosmc"]
    handles = [Line2D([], [], label=r.label, linewidth=1.3, **r.style.kwargs()) for r in runs]
    if runs and plot.onset is not None:
        handles.append(Line2D([], [], color=plot_style.ONSET_COLOR, dashes=(3.0, 2.0),
                              label=f"disturbance onset ({plot.onset:g} s)"))
    band, gs = fixed_grid(fig, 6, 2, len(handles))
    if handles:
        legend_row(fig, band, handles, columnspacing=2.0, borderaxespad=0.5)
    first = None
    for i, ch in enumerate(CHANNELS):
        for j, mu in enumerate(("mu1", "mu2")):
            ax = fig.add_subplot(gs[i, j], sharex=first)
            first = first or ax
            ax.set_title(f"({PANEL[2 * i + j]}) {mu}, channel {i + 1} ({ch})", loc="left")
            ax.set_ylabel(f"{mu} [-]")
            mark_onset(ax, plot.onset)
            for run in runs:
                draw_run(ax, run, column(run, "t"), column(run, f"{mu}_{i + 1}"))
            time_axes(ax, plot, last_row=(i == 5))
            if not runs:
                no_data(ax, "no run with law asosmc")


def power_spectrum(t: np.ndarray, y: np.ndarray):
    """One-sided Welch power spectral density (Hann window, 50 % overlap, mean removed).

    Returns (f [Hz], P [unit^2/Hz]) or None when there are fewer than 16 finite samples.
    """
    ok = np.isfinite(y)
    if ok.sum() < 16 or t.size < 2:
        return None
    t, y = t[ok], y[ok]
    dt = float(np.median(np.diff(t)))
    if not dt > 0.0:
        return None
    n = y.size
    seg = min(PSD_SEGMENT, 1 << int(math.floor(math.log2(n))))
    hop = seg // 2
    window = np.hanning(seg)
    scale = 1.0 / (np.sum(window ** 2) / dt)
    acc = np.zeros(seg // 2 + 1)
    count = 0
    for start in range(0, n - seg + 1, hop):
        chunk = y[start:start + seg]
        spec = np.fft.rfft((chunk - chunk.mean()) * window)
        acc += np.abs(spec) ** 2
        count += 1
    psd = acc * scale / count
    psd *= 2.0  # one-sided
    f = np.fft.rfftfreq(seg, dt)
    return f[1:-1], psd[1:-1]  # without DC (mean removed) and the Nyquist bin


def input_spectra(fig, plot: Plot):
    """Power spectrum of u2..u4 per controller: chattering shows as power at high frequency."""
    cutoff = Line2D([], [], color="#444444", linewidth=0.8, dashes=(1.0, 1.5),
                    label=f"hf cutoff ({plot.hf_cutoff_hz:g} Hz)")
    handles = legend_handles(plot, None, extra_handles=[cutoff], onset=False, divergence=False)
    band, gs = fixed_grid(fig, 1, 3, len(handles))
    legend_row(fig, band, handles)
    runs = plot.with_data
    for k, u in enumerate(("u2", "u3", "u4")):
        ax = fig.add_subplot(gs[0, k])
        unit = "N" if u != "u4" else "N m"
        ax.set_title(f"({PANEL[k]}) {u}", loc="left")
        ax.set_xlabel("f [Hz]")
        ax.set_ylabel(f"PSD of {u} [{unit}²/Hz]")
        drawn = False
        for run in runs:
            spec = power_spectrum(column(run, "t"), column(run, u))
            if spec is None:
                continue
            f, p = spec
            p = np.where(p > 0.0, p, np.nan)
            if np.all(np.isnan(p)):
                continue
            ax.loglog(f, p, **run.style.kwargs())
            drawn = True
        ax.axvline(plot.hf_cutoff_hz, color="#444444", linewidth=0.8, dashes=(1.0, 1.5))
        # The PSD spans ten decades and more: eight unlabelled minor ticks in each add nothing
        # to read but half the figure's drawing time.
        ax.yaxis.set_minor_locator(NullLocator())
        if not drawn:
            no_data(ax, "no spectrum")


def metrics_chart(fig, plot: Plot):
    """RMSE per axis before and after the disturbance onset, per controller (log scale)."""
    names = [n for n in ("before_disturbance", "after_disturbance")
             if any(n in w for w in plot.windows.values())]
    if not names:
        names = ["whole"]
    hatch = Patch(facecolor="white", edgecolor="#444444", hatch="////",
                  label="window incomplete (run diverged)")
    handles = [Patch(facecolor=r.style.color, label=r.label) for r in plot.runs]
    if any(r.diverged for r in plot.runs):
        handles.append(hatch)
    band, gs = fixed_grid(fig, len(names), 2, len(handles), bottom_in=0.25)
    legend_row(fig, band, handles, handlelength=2.0, columnspacing=2.0, borderaxespad=0.5)
    groups = (("position", ("x", "y", "z"), "m"), ("attitude", ("roll", "pitch", "yaw"), "rad"))
    n = max(len(plot.runs), 1)
    width = 0.8 / n
    for i, wname in enumerate(names):
        for j, (title, axes_names, unit) in enumerate(groups):
            ax = fig.add_subplot(gs[i, j])
            ax.set_title(f"({PANEL[2 * i + j]}) {title}, {wname.replace('_', ' ')}", loc="left")
            ax.set_ylabel(f"RMSE [{unit}]")
            ax.set_yscale("log")
            ax.grid(axis="x", visible=False)
            drawn = False
            for k, run in enumerate(plot.runs):
                w = plot.windows.get(run.name, {}).get(wname)
                if w is None:
                    continue
                values = []
                for a in axes_names:
                    m = (w.get("axes") or {}).get(a) or {}
                    v = outdir_io.number_or_none(m.get("rmse"))
                    values.append(v if v is not None and v > 0.0 else np.nan)
                x = np.arange(len(axes_names)) - 0.4 + width * (k + 0.5)
                incomplete = not claims.window_complete(run.record, w)
                ax.bar(x, values, width=width * 0.92, color=run.style.color,
                       hatch="////" if incomplete else None,
                       edgecolor="#444444" if incomplete else run.style.color, linewidth=0.5)
                drawn = drawn or not all(np.isnan(values))
            ax.set_xticks(np.arange(len(axes_names)))
            ax.set_xticklabels(axes_names)
            if not drawn:
                no_data(ax, "no metrics")


DRAW = {
    "fig3_trajectory_3d": fig3_trajectory_3d,
    "fig4_states": fig4_states,
    "fig5_attitude_errors": fig5_attitude_errors,
    "fig6_inputs": fig6_inputs,
    "sliding_variables": sliding_variables,
    "asosmc_mu": asosmc_mu,
    "input_spectra": input_spectra,
    "metrics_chart": metrics_chart,
}
FIGURES = figure_catalog.CATALOG

FORMATS = ("png", "pdf", "svg")

# zlib level of the PNG files. An RGB file (the background is opaque: no alpha channel) at level
# 1 encodes in half the time of matplotlib's RGBA file at level 6, and is 3 % smaller (measured
# on the paper's fig4).
PNG_COMPRESS_LEVEL = 1

# No timestamps or tool versions in the files: two renders are byte-identical.
METADATA = {
    "png": {},  # save_png writes no text chunk at all
    "pdf": {"Creator": None, "Producer": None, "CreationDate": None, "ModDate": None},
    "svg": {"Creator": None, "Date": None, "Format": None, "Type": None},
}


def pin_titles(fig):
    """Fixes each panel's title just above it, higher where the y axis shows a scale factor
    (1e-3) under it. matplotlib's own placement measures every tick label of the panel again
    at each draw, a third of a figure's time."""
    for ax in fig.axes:
        text = ax.get_title(loc="left")
        if not text:
            continue
        formatter = ax.yaxis.get_major_formatter()
        formatter.set_locs(ax.yaxis.get_majorticklocs())
        pad = matplotlib.rcParams["axes.titlepad"] + (
            TITLE_OVER_OFFSET_PT if formatter.get_offset() else 0.0)
        ax.set_title(text, loc="left", y=1.0, pad=pad)


def thin_log_minor_ticks(fig):
    """Minor ticks at 2 and 5 times each power of ten on a logarithmic axis spanning more than
    LOG_MINOR_DECADES decades: unlabelled there, the other six per decade add nothing to read but
    a third of the figure's drawing time (each tick is a few matplotlib artists)."""
    for ax in fig.axes:
        if not ax.axison or not hasattr(ax, "get_yscale") or ax.name != "rectilinear":
            continue
        for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
            if axis.get_scale() != "log" or isinstance(axis.get_minor_locator(), NullLocator):
                continue
            lo, hi = sorted(lim)
            if lo > 0.0 and math.log10(hi / lo) > LOG_MINOR_DECADES:
                axis.set_minor_locator(LogLocator(base=10.0, subs=(2.0, 5.0)))


class InView(Locator):
    """The locations of another locator that lie in the view (with a hair's margin for
    rounding). matplotlib makes a tick object, a few artists, for every location it is given
    and draws only those in view: a third of the paper figures' ticks were never drawn."""

    def __init__(self, inner: Locator):
        self.inner = inner

    def set_axis(self, axis):
        super().set_axis(axis)
        self.inner.set_axis(axis)

    def __call__(self):
        locs = self.inner()
        lo, hi = sorted(self.axis.get_view_interval())
        margin = 1e-9 * max(abs(lo), abs(hi), hi - lo)
        return [v for v in locs if lo - margin <= v <= hi + margin]

    def tick_values(self, vmin, vmax):
        return self.inner.tick_values(vmin, vmax)


def only_ticks_in_view(fig):
    """Every 2-D axis of the figure locates its ticks through InView."""
    for ax in fig.axes:
        if ax.name != "rectilinear":
            continue
        for axis in (ax.xaxis, ax.yaxis):
            for get, put in ((axis.get_major_locator, axis.set_major_locator),
                             (axis.get_minor_locator, axis.set_minor_locator)):
                inner = get()
                if not isinstance(inner, (InView, NullLocator)):
                    put(InView(inner))


def render(entry: figure_catalog.FigureEntry, plot: Plot):
    # A figure of its own (not pyplot's: its import costs a tenth of a second), no layout
    # engine: fixed_grid places the axes.
    fig = Figure(figsize=entry.size_in)
    FigureCanvasAgg(fig)
    DRAW[entry.name](fig, plot)
    thin_log_minor_ticks(fig)
    pin_titles(fig)
    only_ticks_in_view(fig)
    return fig


_SVG_ID = re.compile(r'id="([a-z])([0-9a-f]{10})"')


def canonical_svg_ids(text: str) -> str:
    """Renames matplotlib's hashed SVG ids to sequential ones, in order of definition.

    matplotlib 3.6 hashes a clip path's id() (a memory address) into its SVG id, so the ids of
    path clips change from run to run even with svg.hashsalt fixed; numbering them makes the
    file depend on the drawing only.
    """
    mapping = {}
    for m in _SVG_ID.finditer(text):
        old = m.group(1) + m.group(2)
        if old not in mapping:
            mapping[old] = f"{m.group(1)}{len(mapping):010d}"
    if not mapping:
        return text
    pattern = re.compile(r"\b(" + "|".join(map(re.escape, mapping)) + r")\b")
    return pattern.sub(lambda m: mapping[m.group(1)], text)


def save_png(fig, path: str):
    """The figure as an RGB PNG at PNG_DPI: drawn once by Agg (as savefig draws it), encoded by
    PIL without the alpha channel, with the resolution and no other chunk (no software name)."""
    from PIL import Image

    dpi = fig.dpi
    fig.set_dpi(plot_style.PNG_DPI)
    try:
        fig.canvas.draw()
        rgb = np.ascontiguousarray(np.asarray(fig.canvas.buffer_rgba())[..., :3])
    finally:
        fig.set_dpi(dpi)
    Image.fromarray(rgb, "RGB").save(path, format="png", compress_level=PNG_COMPRESS_LEVEL,
                                     dpi=(plot_style.PNG_DPI, plot_style.PNG_DPI))


def save_atomic(fig, path: str, fmt: str):
    """Writes to a temporary name, then renames: a half-written file never has the real name."""
    tmp = f"{path}.tmp"
    try:
        if fmt == "png":
            save_png(fig, tmp)
        else:
            fig.savefig(tmp, format=fmt, dpi=plot_style.PNG_DPI, metadata=METADATA[fmt])
        if fmt == "svg":
            with open(tmp, encoding="utf-8") as f:
                text = canonical_svg_ids(f.read())
            with open(tmp, "w", encoding="utf-8", newline="\n") as f:
                f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def save_figures(entries, draw, directory: str, formats) -> list:
    """Draws each catalog entry (draw(entry) returns a Figure) under plot_style's settings and
    saves it in each format (save_atomic); returns the paths written."""
    os.makedirs(directory, exist_ok=True)
    written = []
    with matplotlib.rc_context(plot_style.rc_params()):
        for spec in entries:
            fig = draw(spec)
            try:
                for fmt in formats:
                    path = os.path.join(directory, f"{spec.name}.{fmt}")
                    save_atomic(fig, path, fmt)
                    written.append(path)
            finally:
                if fig.canvas.manager is not None:  # a pyplot figure (sweep, tune)
                    import matplotlib.pyplot as plt

                    plt.close(fig)
    return written


# The Plot the worker processes draw: set before they fork, so each inherits it without
# pickling the time series.
_FORKED_PLOT = None
# Heaviest first (CPU time of each on the paper's run), so the last figure to start is a light
# one and the workers finish together.
_DRAW_ORDER = ("asosmc_mu", "fig6_inputs", "input_spectra", "fig4_states", "sliding_variables",
               "metrics_chart", "fig5_attitude_errors", "fig3_trajectory_3d")


def _draw_in_worker(job):
    name, directory, formats = job
    entry = next(e for e in FIGURES if e.name == name)
    return name, save_figures([entry], lambda spec: render(spec, _FORKED_PLOT), directory,
                              formats)


def write_figures(plot: Plot, directory: str, formats=FORMATS, progress=None,
                  workers: int | None = None) -> list:
    """Draws every figure of a run and saves it in each format; returns the paths written.

    The figures are drawn in `workers` forked processes (default: one per CPU, at most one per
    figure); each figure's bytes depend on the data alone, so the parallel drawing writes the
    same files as a serial one. progress(text): told of the stage and of each figure done.
    """
    names = [n for n in _DRAW_ORDER if any(e.name == n for e in FIGURES)]
    names += [e.name for e in FIGURES if e.name not in names]
    if workers is None:
        workers = min(len(names), os.cpu_count() or 1)
    if progress:
        progress(f"drawing {len(names)} figures ({','.join(formats)}) in {workers} "
                 f"process{'es' if workers > 1 else ''} into {directory}")
    done = {}
    if workers <= 1 or "fork" not in multiprocessing.get_all_start_methods():
        for k, name in enumerate(names):
            done[name] = save_figures([e for e in FIGURES if e.name == name],
                                      lambda spec: render(spec, plot), directory, formats)
            if progress:
                progress(f"  {name} ({k + 1}/{len(names)})")
    else:
        global _FORKED_PLOT
        _FORKED_PLOT = plot
        os.makedirs(directory, exist_ok=True)
        try:
            with multiprocessing.get_context("fork").Pool(workers) as pool:
                jobs = [(n, directory, tuple(formats)) for n in names]
                for k, (name, paths) in enumerate(pool.imap_unordered(_draw_in_worker, jobs)):
                    done[name] = paths
                    if progress:
                        progress(f"  {name} ({k + 1}/{len(names)})")
        finally:
            _FORKED_PLOT = None
    return [p for e in FIGURES for p in done[e.name]]
