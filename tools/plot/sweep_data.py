"""A quadsmc sweep folder (samples.csv + summary.json) loaded and checked (numpy, no matplotlib):
what the sweep figures (sweep_figures.py) and the sweep page (sweep_page.py) draw from.

The main metrics are summary.json's `compare` list followed by the position and attitude RMSE
after the disturbance onset (`after_disturbance.<axis>.rmse`) when samples.csv has them.
Before anything is drawn, summary.json is checked against samples.csv (counts, quantiles, win
counts), so nothing drawn ever mixes two sweeps.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

import numpy as np

import outdir_io
import plot_style

AFTER_ONSET = tuple(f"after_disturbance.{a}.rmse" for a in outdir_io.AXES)
# A panel is logarithmic when its largest positive value exceeds its smallest by this factor.
SPREAD_FOR_LOG = 30.0
# Relative tolerance of the summary.json versus samples.csv check (the same type-7 formula on
# the same doubles; only the order of operations may differ).
CHECK_RTOL = 1e-9

UNITS = {"rmse": "", "max_abs": "", "iae": " s", "itae": " s²"}
AXIS_UNIT = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}
INPUT_UNIT = {"effort": ("N² s", "N² m² s"), "total_variation_rate": ("N/s", "N m/s"),
              "hf_power_share": ("-", "-")}
OTHER_UNIT = {"z_step.settling_time": "s", "z_step.overshoot_percent": "%"}


class InconsistentError(outdir_io.InputError):
    """summary.json does not describe samples.csv (exit code 2)."""


@dataclass
class SweepData:
    summary: dict
    samples: outdir_io.SweepSamples
    controllers: list  # names, in summary.json order
    metrics: list  # the main metrics
    styles: dict  # controller -> plot_style.LineStyle

    @property
    def count(self) -> int:
        return int(self.samples.sample.size)

    def stats(self, controller: str, metric: str) -> dict:
        c = self.controllers.index(controller)
        return self.summary["controllers"][c]["metrics"][metric]

    def completed(self, controller: str, metric: str) -> np.ndarray:
        """The metric over the samples where the controller completed, nan left out."""
        v = self.samples.values[(controller, metric)]
        return v[self.samples.status[controller] & ~np.isnan(v)]


# ---------------------------------------------------------------------------------------------
# Loading and checking


def main_metrics(summary: dict, header: list) -> list:
    """summary.json's compare list, then the after-onset RMSEs that samples.csv has."""
    first = summary["controllers"][0]["name"]
    extra = [m for m in AFTER_ONSET if f"{first}.{m}" in header and m not in summary["compare"]]
    return list(summary["compare"]) + extra


def load(outdir: str) -> SweepData:
    summary = outdir_io.load_sweep_summary(outdir)
    controllers = [c["name"] for c in summary["controllers"]]
    header = outdir_io.samples_header(outdir)
    metrics = main_metrics(summary, header)
    samples = outdir_io.load_samples(outdir, controllers, metrics)
    styles = plot_style.assign_styles([(c, c) for c in controllers])
    data = SweepData(summary, samples, controllers, metrics, styles)
    check_consistency(data, os.path.join(outdir, outdir_io.SUMMARY_JSON))
    return data


def quantile7(sorted_values: np.ndarray, q: float):
    """Type-7 quantile of sorted values (docs/sweeps.md, "Statistics"); None when empty."""
    n = sorted_values.size
    if n == 0:
        return None
    h = (n - 1) * q
    lo = int(math.floor(h))
    if lo + 1 >= n:
        return float(sorted_values[lo])
    return float(sorted_values[lo] + (h - lo) * (sorted_values[lo + 1] - sorted_values[lo]))


def paired_wins(data: SweepData, a: str, b: str, metric: str) -> tuple:
    """(a wins, b wins, ties) sample by sample: lower wins, diverged and nan lose, else tie."""
    va, vb = data.samples.values[(a, metric)], data.samples.values[(b, metric)]
    # Rank: 0 a number, 1 nan, 2 diverged; the lower rank wins, equal ranks compare values.
    ra = np.where(data.samples.status[a], np.where(np.isnan(va), 1, 0), 2)
    rb = np.where(data.samples.status[b], np.where(np.isnan(vb), 1, 0), 2)
    both = (ra == 0) & (rb == 0)
    a_wins = (ra < rb) | (both & (va < vb))
    b_wins = (rb < ra) | (both & (vb < va))
    return int(a_wins.sum()), int(b_wins.sum()), int((~a_wins & ~b_wins).sum())


def _mismatch(where: str, reported, computed, path: str):
    raise InconsistentError(f"{path}: {where} = {reported}, but samples.csv gives {computed} "
                            "(are the two files of the same sweep?)")


def _close(reported, computed) -> bool:
    value = outdir_io.number_or_none(reported)
    if computed is None or value is None:
        return computed is None and reported is None
    return abs(value - computed) <= CHECK_RTOL * max(abs(computed), 1e-300)


def check_consistency(data: SweepData, path: str):
    """summary.json's counts, quantiles and win counts are those of samples.csv."""
    if data.summary["samples"] != data.count:
        _mismatch("samples", data.summary["samples"], data.count, path)
    for i, c in enumerate(data.controllers):
        entry = data.summary["controllers"][i]
        where = f"controllers[{i}] ({c})"
        done = int(data.samples.status[c].sum())
        if entry["completed"] != done:
            _mismatch(f"{where}.completed", entry["completed"], done, path)
        for reason in outdir_io.REASONS:
            n = data.samples.reason[c].count(reason)
            if entry["divergences"][reason] != n:
                _mismatch(f"{where}.divergences.{reason}", entry["divergences"][reason], n, path)
        for m in data.metrics:
            stats = entry["metrics"].get(m)
            if not isinstance(stats, dict):
                raise outdir_io.InputError(f"{path}: {where}.metrics has no {m!r}")
            values = np.sort(data.completed(c, m))
            missing = done - values.size
            for key, got in (("n", values.size), ("missing", missing)):
                if stats.get(key) != got:
                    _mismatch(f"{where}.metrics.{m}.{key}", stats.get(key), got, path)
            for key, q in (("median", 0.5), ("p5", 0.05), ("p95", 0.95)):
                got = quantile7(values, q)
                if not _close(stats.get(key), got):
                    _mismatch(f"{where}.metrics.{m}.{key}", stats.get(key), got, path)
    for i, p in enumerate(data.summary["paired"]):
        if p["metric"] not in data.metrics or not {p["a"], p["b"]} <= set(data.controllers):
            raise outdir_io.InputError(f"{path}: paired[{i}] names {p['a']!r}, {p['b']!r}, "
                                       f"{p['metric']!r}: not controllers and compare metrics "
                                       "of this summary")
        got = paired_wins(data, p["a"], p["b"], p["metric"])
        if (p["a_wins"], p["b_wins"], p["ties"]) != got:
            _mismatch(f"paired[{i}] (a_wins, b_wins, ties)",
                      (p["a_wins"], p["b_wins"], p["ties"]), got, path)


# ---------------------------------------------------------------------------------------------
# Labels


def metric_unit(metric: str) -> str:
    if metric in OTHER_UNIT:
        return OTHER_UNIT[metric]
    parts = metric.split(".")
    if len(parts) == 3 and parts[1] in AXIS_UNIT and parts[2] in UNITS:
        return AXIS_UNIT[parts[1]] + UNITS[parts[2]]
    if len(parts) == 3 and parts[1] in outdir_io.INPUTS and parts[2] in INPUT_UNIT:
        return INPUT_UNIT[parts[2]][parts[1] == "u4"]
    return "-"


def metric_title(metric: str) -> str:
    """"after_disturbance.x.rmse" -> "x rmse"; the window is the figure's."""
    parts = metric.split(".")
    return " ".join(parts[1:]).replace("_", " ") if len(parts) > 1 else metric


def window_of(metric: str) -> str:
    return metric.split(".")[0]


def panel_order(metric: str) -> int:
    """Axis metrics in the order x y z roll pitch yaw (position row, attitude row), then the
    others (a stable sort keeps their order)."""
    parts = metric.split(".")
    return outdir_io.AXES.index(parts[1]) if len(parts) == 3 and parts[1] in outdir_io.AXES \
        else len(outdir_io.AXES)


def windows(metrics: list) -> list:
    """The metric windows of the main metrics, in order of first appearance."""
    seen = []
    for m in metrics:
        if window_of(m) not in seen:
            seen.append(window_of(m))
    return seen
