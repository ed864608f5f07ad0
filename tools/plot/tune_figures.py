"""The figure of a quadsmc tune folder (tune.json + <controller>/history.csv, loaded by
tune_data.py), drawn with matplotlib (Agg).

- tune_convergence: per tuned controller, the best cost so far against the evaluation number
  (a step line), with every evaluation's own cost as a faint dot. Candidates that diverged, were
  rejected or were invalid cost the penalty or more (docs/tuning.md "Cost"); they are drawn as
  crosses on a band above the plot's finite range so that they never squash the scale. The
  y axis is logarithmic when every cost is positive.

Files are written as figures.py writes them (no timestamps, canonical SVG ids): two renders of
one folder are byte-identical.
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import figures  # noqa: E402
import plot_style  # noqa: E402
# load and its types here too: the tests and quadsmc_plot.py reach them through this module.
from tune_data import ControllerHistory, TuneData, TuneFolderError, load  # noqa: E402,F401


@dataclass
class Entry:
    name: str


def draw_convergence(data: TuneData):
    fig, ax = plt.subplots(figsize=(plot_style.PAGE_WIDTH_IN, plot_style.PAGE_WIDTH_IN * 0.45))
    finite = [h.cost[~h.failed & (h.cost < data.penalty)] for h in data.controllers]
    values = np.concatenate(finite) if finite else np.array([])
    log = values.size > 0 and bool(np.all(values > 0))
    top = float(values.max()) if values.size else data.penalty
    bottom = float(values.min()) if values.size else 0.0
    band = top * 3.0 if log else top + 0.1 * (top - bottom + 1e-12)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, h in enumerate(data.controllers):
        color = colors[i % len(colors)]
        shown = np.where(h.failed | (h.cost >= data.penalty), band, h.cost)
        ok = ~(h.failed | (h.cost >= data.penalty))
        ax.scatter(h.evaluation[ok], shown[ok], s=4, color=color, alpha=0.25, linewidths=0)
        ax.scatter(h.evaluation[~ok], shown[~ok], s=8, color=color, alpha=0.4, marker="x",
                   linewidths=0.6)
        best = np.minimum.accumulate(np.where(ok, h.cost, np.inf))
        has = np.isfinite(best)
        label = f"{h.name} ({int((~ok).sum())} failed)"
        if has.any():
            ax.step(h.evaluation[has], best[has], where="post", color=color, label=label)
        else:
            ax.plot([], [], color=color, label=f"{h.name}: no completed flight")
    if log:
        ax.set_yscale("log")
    ax.axhline(band, color="0.6", linewidth=0.5, linestyle=":")
    ax.annotate("diverged / rejected", (0.0, band), xycoords=("axes fraction", "data"),
                fontsize="x-small", color="0.4", va="bottom")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("cost (best so far: line)")
    ax.set_title(f"{data.algorithm}, budget {data.budget} per controller")
    ax.grid(True, which="both", alpha=0.3)
    fig.legend(loc="lower center", fontsize="x-small", ncol=4, frameon=False)
    fig.tight_layout(rect=(0.0, 0.08, 1.0, 1.0))
    return fig


def write_tune_figures(data: TuneData, directory: str, formats) -> list:
    return figures.save_figures([Entry("tune_convergence")], lambda e: draw_convergence(data),
                                directory, formats)
