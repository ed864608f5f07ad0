"""The figures of a quadsmc sweep folder (samples.csv + summary.json), drawn with matplotlib (Agg).

- sweep_completion: per controller, the share of samples that completed (Wilson 95 % interval of
  summary.json) and what ended the others, with the counts.
- sweep_<window> (one per metric window of the main metrics): per metric, the distribution over
  the completed runs of each controller. Every sample is a dot; the box spans the interquartile
  range, the whiskers end at summary.json's 5th and 95th percentiles and the line is its median,
  with the median's bootstrap 95 % interval shaded. Under each controller's name: how many of the
  samples completed (the diverged ones have no metrics; they are counted, never dropped
  silently) and how many values do not exist (nan). Logarithmic when the values span more than
  SPREAD_FOR_LOG.
- sweep_win_rates: per pair of controllers and `compare` metric, the paired win rates of
  summary.json (a diverged run loses to a completed one).

The data are loaded and checked by sweep_data.py (the main metrics, summary.json against
samples.csv). Files are written as figures.py writes them (no timestamps, canonical SVG ids): two
renders of one folder are byte-identical.
"""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Patch, Rectangle  # noqa: E402
from matplotlib.transforms import blended_transform_factory  # noqa: E402

import figure_catalog  # noqa: E402
import figures  # noqa: E402
import plot_style  # noqa: E402
# load, paired_wins, ... here too: the tests and quadsmc_plot.py reach them through this module.
from sweep_data import (SPREAD_FOR_LOG, InconsistentError, SweepData, load,  # noqa: E402,F401
                        metric_title, metric_unit, panel_order, paired_wins, quantile7,
                        window_of, windows)

# Dots of one controller are spread over this width (the box is BOX_WIDTH wide).
JITTER_WIDTH, BOX_WIDTH = 0.56, 0.42
GOLDEN = 0.6180339887498949
REASON_STYLE = {  # what ended a diverged run: grey shades with hatching, in REASONS order
    "non_finite_state": ("#4d4d4d", "xxxx"),
    "attitude_limit": ("#8c8c8c", "////"),
    "position_limit": ("#c8c8c8", "...."),
}


def catalog(data: SweepData) -> list:
    """The figures of this sweep (their number depends on its metric windows and controllers)."""
    _p, _c = plot_style.PAGE_WIDTH_IN, plot_style.COLUMN_WIDTH_IN
    entries = [figure_catalog.FigureEntry(
        "sweep_completion", (_c, 2.8),
        "Completion rate per controller (Wilson 95 % interval) and what ended the diverged "
        "runs, with the counts.")]
    for w in windows(data.metrics):
        n = sum(window_of(m) == w for m in data.metrics)
        rows = math.ceil(n / min(n, 3))
        entries.append(figure_catalog.FigureEntry(
            f"sweep_{w}", (_p, 0.45 + 2.1 * rows),
            f"Distribution of the {w.replace('_', ' ')} metrics over the completed runs: dots "
            "are samples, boxes the interquartile range, whiskers the 5th and 95th "
            "percentiles, lines the medians (shaded: their bootstrap 95 % interval); the "
            "completed count under each controller."))
    if data.summary["paired"]:
        entries.append(figure_catalog.FigureEntry(
            "sweep_win_rates", (_p, 0.9 + 0.24 * len(data.summary["compare"])),
            "Paired win rates: on how many samples each controller of a pair has the lower "
            "value (a diverged run loses to a completed one; ties in grey: both diverged, or "
            "equal)."))
    return entries


# ---------------------------------------------------------------------------------------------
# Figures


def legend_axes(fig, cell, handles):
    ax = fig.add_subplot(cell)
    ax.axis("off")
    ax.legend(handles=handles, loc="center", ncol=figures.legend_columns(fig, len(handles)),
              borderaxespad=0.0)
    return ax


def completion(fig, data: SweepData):
    gs = fig.add_gridspec(2, 1, height_ratios=[0.34, 1.0])
    handles = [Patch(facecolor="#ffffff", edgecolor="#444444", label="completed (own colour)")]
    handles += [Patch(facecolor=col, hatch=hatch, edgecolor="#444444",
                      label=reason.replace("_", " ")) for reason, (col, hatch) in
                REASON_STYLE.items()]
    legend_axes(fig, gs[0], handles)
    ax = fig.add_subplot(gs[1])
    ax.grid(axis="x", visible=False)
    n = data.count
    for k, c in enumerate(data.controllers):
        entry = data.summary["controllers"][k]
        done = int(data.samples.status[c].sum())
        bottom = 0.0
        ax.bar(k, done / n * 100.0, width=0.6, color=data.styles[c].color, gid=f"completed/{c}")
        bottom = done / n * 100.0
        for reason, (col, hatch) in REASON_STYLE.items():
            count = data.samples.reason[c].count(reason)
            if count:
                ax.bar(k, count / n * 100.0, width=0.6, bottom=bottom, color=col, hatch=hatch,
                       edgecolor="#444444", linewidth=0.4, gid=f"{reason}/{c}")
                bottom += count / n * 100.0
        lo, hi = (100.0 * v for v in entry["completion_rate_ci95"])
        ax.errorbar(k, done / n * 100.0, yerr=[[done / n * 100.0 - lo], [hi - done / n * 100.0]],
                    color="#000000", capsize=3, linewidth=0.8, gid=f"ci95/{c}")
        ax.text(k, 101.5, f"{done}/{n}", ha="center", va="bottom")
    ax.set_xticks(range(len(data.controllers)))
    ax.set_xticklabels(data.controllers)
    ax.set_xlim(-0.6, len(data.controllers) - 0.4)
    ax.set_ylim(0.0, 112.0)
    ax.set_yticks([0, 20, 40, 60, 80, 100])
    ax.set_ylabel("share of samples [%]")


def jitter(samples: np.ndarray) -> np.ndarray:
    """A fixed offset per sample index in [-1/2, 1/2) (golden-ratio sequence: deterministic)."""
    return np.mod(samples.astype(np.float64) * GOLDEN, 1.0) - 0.5


def tick_label(data: SweepData, c: str, m: str) -> str:
    """The controller, completed / samples, and how many completed runs have no value."""
    done = int(data.samples.status[c].sum())
    missing = done - data.completed(c, m).size
    text = f"{c}\n{done}/{data.count}"
    return text + (f"\n{missing} nan" if missing else "")


def distribution_panel(ax, data: SweepData, metric: str):
    drawn = []
    below = blended_transform_factory(ax.transData, ax.transAxes)
    for k, c in enumerate(data.controllers):
        ok = data.samples.status[c] & ~np.isnan(data.samples.values[(c, metric)])
        values = data.samples.values[(c, metric)][ok]
        stats = data.stats(c, metric)
        if values.size == 0:
            ax.text(k, 0.5, "no completed\nrun", transform=below, ha="center", va="center",
                    color="#555555")
            continue
        drawn.append(values)
        colour = data.styles[c].color
        ax.scatter(k + JITTER_WIDTH * jitter(data.samples.sample[ok]), values, s=2.0,
                   color=colour, alpha=0.45, linewidths=0, zorder=2, gid=f"samples/{c}")
        ordered = np.sort(values)
        box = {"med": stats["median"], "q1": quantile7(ordered, 0.25),
               "q3": quantile7(ordered, 0.75), "whislo": stats["p5"], "whishi": stats["p95"],
               "fliers": []}
        parts = ax.bxp([box], positions=[k], widths=BOX_WIDTH, showfliers=False,
                       patch_artist=True, manage_ticks=False,
                       boxprops={"facecolor": "none", "edgecolor": "#222222", "linewidth": 0.8},
                       whiskerprops={"color": "#222222", "linewidth": 0.8},
                       capprops={"color": "#222222", "linewidth": 0.8},
                       medianprops={"color": "#000000", "linewidth": 1.4})
        for artist in parts["medians"]:
            artist.set_gid(f"median/{c}")
            artist.set_zorder(4)
        for j, artist in enumerate(parts["caps"]):
            artist.set_gid(f"{('p5', 'p95')[j]}/{c}")
        ci = stats.get("median_ci95")
        if isinstance(ci, list) and len(ci) == 2 and None not in ci:
            ax.add_patch(Rectangle((k - BOX_WIDTH / 2, ci[0]), BOX_WIDTH, ci[1] - ci[0],
                                   facecolor=colour, alpha=0.35, edgecolor="none", zorder=3,
                                   gid=f"median_ci95/{c}"))
    ax.set_xticks(range(len(data.controllers)))
    ax.set_xticklabels([tick_label(data, c, metric) for c in data.controllers])
    ax.set_xlim(-0.6, len(data.controllers) - 0.4)
    ax.grid(axis="x", visible=False)
    ax.set_ylabel(f"{metric_title(metric)} [{metric_unit(metric)}]")
    if drawn:
        every = np.concatenate(drawn)
        finite = every[np.isfinite(every)]
        if finite.size and finite.min() > 0.0 and finite.max() > SPREAD_FOR_LOG * finite.min():
            ax.set_yscale("log")


def distributions(fig, data: SweepData, window: str):
    metrics = sorted((m for m in data.metrics if window_of(m) == window), key=panel_order)
    ncols = min(len(metrics), 3)
    nrows = math.ceil(len(metrics) / ncols)
    gs = fig.add_gridspec(nrows + 1, ncols, height_ratios=[0.16] + [1.0] * nrows)
    handles = [Patch(facecolor=data.styles[c].color, label=c) for c in data.controllers]
    handles.append(Patch(facecolor="none", edgecolor="none",
                         label="under each name: completed / samples (diverged runs have no "
                               "value)"))
    legend_axes(fig, gs[0, :], handles)
    for k, m in enumerate(metrics):
        ax = fig.add_subplot(gs[k // ncols + 1, k % ncols])
        ax.set_title(f"({figures.PANEL[k]}) {metric_title(m)}, {window.replace('_', ' ')}",
                     loc="left")
        distribution_panel(ax, data, m)


def win_rates(fig, data: SweepData):
    pairs = []
    for p in data.summary["paired"]:
        if (p["a"], p["b"]) not in pairs:
            pairs.append((p["a"], p["b"]))
    compare = list(data.summary["compare"])
    gs = fig.add_gridspec(2, len(pairs), height_ratios=[0.5, 0.24 * len(compare) + 0.2])
    handles = [Patch(facecolor=data.styles[c].color, label=f"{c} wins")
               for c in data.controllers]
    handles.append(Patch(facecolor="#dddddd", label="tie"))
    legend_axes(fig, gs[0, :], handles)
    first = None
    for j, (a, b) in enumerate(pairs):
        ax = fig.add_subplot(gs[1, j], sharey=first)
        first = first or ax
        ax.set_title(f"({figures.PANEL[j]}) {a} vs {b}", loc="left")
        ax.grid(axis="y", visible=False)
        for i, m in enumerate(compare):
            p = next((p for p in data.summary["paired"]
                      if p["a"] == a and p["b"] == b and p["metric"] == m), None)
            if p is None:
                continue
            left = 0.0
            for key, colour, who in (("a_wins", data.styles[a].color, a),
                                     ("ties", "#dddddd", "tie"),
                                     ("b_wins", data.styles[b].color, b)):
                width = 100.0 * p[key] / data.count
                ax.barh(i, width, left=left, height=0.7, color=colour,
                        gid=f"{key}/{a}/{b}/{m}")
                if width >= 12.0:
                    ax.text(left + width / 2, i, f"{width:.0f}", ha="center", va="center",
                            color="#000000" if who == "tie" else "#ffffff")
                left += width
        ax.set_xlim(0.0, 100.0)
        ax.set_xlabel("share of samples [%]")
        ax.tick_params(axis="y", labelleft=(j == 0))
        if j == 0:
            ax.set_yticks(range(len(compare)))
            ax.set_yticklabels(compare)
            ax.invert_yaxis()  # the first metric on top (shared by every panel)


def render(entry: figure_catalog.FigureEntry, data: SweepData):
    fig = plt.figure(figsize=entry.size_in, layout="constrained")
    if entry.name == "sweep_completion":
        completion(fig, data)
    elif entry.name == "sweep_win_rates":
        win_rates(fig, data)
    else:
        distributions(fig, data, entry.name[len("sweep_"):])
    return fig


def write_sweep_figures(data: SweepData, directory: str, formats=("png",)) -> list:
    """Draws every sweep figure and saves it in each format; returns the paths written."""
    return figures.save_figures(catalog(data), lambda e: render(e, data), directory, formats)
