"""The interactive part of a run folder's report.html: the time series decimated for display,
inlined with the charting library and tools/report/report.js (page.py).

The series travel as base64 float32 arrays (a few MB for the paper's run, decoded by the page
in milliseconds); a line longer than DISPLAY_BUCKETS buckets keeps each bucket's minimum and
maximum in the order they occur, so every peak and the band of a chattering signal survive.
The full resolution stays in the CSV files. Nothing here depends on the time of day: the same
output folder gives the same bytes.
"""

from __future__ import annotations

import base64
import math

import numpy as np

import decimate
import outdir_io
from page import MissingLibrary, library_installed  # noqa: F401  (the tests)

# Buckets across the time axis: about the pixel width of a wide chart, so decimation hides
# nothing a screen could show at full zoom-out; each bucket gives two points (min and max).
DISPLAY_BUCKETS = 1500
# The trajectory view draws a path of at most this many points per run (a stride, not min/max:
# the three coordinates must come from the same samples).
PATH_POINTS = 3000

AXES_TITLES = {"x": "x [m]", "y": "y [m]", "z": "z [m]", "phi": "roll φ [rad]",
               "theta": "pitch θ [rad]", "psi": "yaw ψ [rad]"}
REFERENCE = {"x": "x_ref", "y": "y_ref", "z": "z_ref",
             "phi": "phi_des", "theta": "theta_des", "psi": "psi_des"}
CHANNELS = ("x", "y", "z", "roll", "pitch", "yaw")
SLIDING_UNITS = ("m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s")


def _b64(values: np.ndarray) -> str:
    return base64.b64encode(np.ascontiguousarray(values, dtype="<f4").tobytes()).decode("ascii")


def bucket_layout(n: int, buckets: int = DISPLAY_BUCKETS):
    """Samples per bucket (1: no decimation) and the number of buckets for n samples."""
    if n <= 2 * buckets:
        return 1, n
    size = int(math.ceil(n / buckets))
    return size, int(math.ceil(n / size))


def decimate_time(t: np.ndarray, size: int, count: int) -> np.ndarray:
    """The display time axis: each bucket's first and last sample time (size 1: t itself)."""
    if size == 1:
        return t.astype(np.float64)
    first = t[np.arange(count) * size]
    last = t[np.minimum(np.arange(count) * size + size - 1, t.size - 1)]
    return np.column_stack((first, last)).ravel()


def decimate_minmax(y: np.ndarray, size: int, count: int) -> np.ndarray:
    """y on the display axis: per bucket its min and max in the order they occur, nan where a
    bucket has no finite sample (the run ended before it, or diverged to inf)."""
    padded = np.full(count * size, np.nan)
    padded[:min(y.size, padded.size)] = y[:padded.size]
    padded = np.where(np.isfinite(padded), padded, np.nan)
    if size == 1:
        return padded
    first, second, empty = decimate.minmax_indices(padded, np.arange(count + 1) * size)
    out = np.column_stack((padded[first], padded[second]))
    out[empty] = np.nan
    return out.ravel()


def _charts(runs: list) -> list:
    """The chart groups: (group title, [(chart title, [(run, column, label, reference)])]);
    run None: a reference shared by every run (drawn from the longest one)."""
    def per_run(column, law=None):
        return [(r, column, r["name"], False) for r in runs
                if column in r["series"] and law in (None, r["law"])]

    def with_reference(axis, per_run_reference):
        ref = REFERENCE[axis]
        lines = per_run(axis)
        if per_run_reference:
            lines += [(r, ref, f"{r['name']} desired", True) for r in runs if ref in r["series"]]
        elif runs and ref in runs[0]["series"]:
            lines.insert(0, (None, ref, "reference", True))
        return lines

    groups = [
        ("Position", [(AXES_TITLES[a], with_reference(a, False)) for a in ("x", "y", "z")]),
        ("Attitude (reference: each controller's desired angle)",
         [(AXES_TITLES[a], with_reference(a, True)) for a in ("phi", "theta", "psi")]),
        ("Position errors (actual minus reference)",
         [(f"e_{a} [m]", per_run(f"e_{a}")) for a in ("x", "y", "z")]),
        ("Attitude errors (actual minus desired)",
         [(f"e_{a} [rad]", per_run(f"e_{a}")) for a in ("phi", "theta", "psi")]),
        ("Control inputs", [(f"{u} [{'N m' if u == 'u4' else 'N'}]", per_run(u))
                            for u in outdir_io.INPUTS]),
        ("Sliding variables s = c e + e'",
         [(f"s{i} ({ch}) [{unit}]", per_run(f"s{i}"))
          for i, ch, unit in zip(range(1, 7), CHANNELS, SLIDING_UNITS)]),
        ("Adaptive gains μ1, μ2 (ASOSMC, docs/model.md §7)",
         [(f"{mu} channel {i} ({ch})", per_run(f"{mu}_{i}", "asosmc"))
          for i, ch in zip(range(1, 7), CHANNELS) for mu in ("mu1", "mu2")]),
    ]
    out = []
    for title, charts in groups:
        charts = [(c, lines) for c, lines in charts if any(r is not None for r, *_ in lines)]
        if charts:
            out.append((title, charts))
    return out


def _box(values_kept: list, values_wild: list):
    """An axis range from the reference and completed runs, widened to a diverged run unless
    it goes more than one span beyond (fig3's rule, so a divergence does not shrink the rest)."""
    def rng(vs):
        vs = [v[np.isfinite(v)] for v in vs]
        vs = [v for v in vs if v.size]
        return (min(float(v.min()) for v in vs), max(float(v.max()) for v in vs)) if vs else None

    kept, wild = rng(values_kept), rng(values_wild)
    lo, hi = kept if kept is not None else (wild if wild is not None else (0.0, 1.0))
    span = max(hi - lo, 0.5)
    if wild is not None and wild[0] >= lo - span and wild[1] <= hi + span:
        lo, hi = min(lo, wild[0]), max(hi, wild[1])
        span = max(hi - lo, 0.5)
    return [lo - 0.05 * span, hi + 0.05 * span]


def _trajectory(runs: list) -> dict | None:
    with_xyz = [r for r in runs if all(c in r["series"] for c in ("x", "y", "z"))
                and r["series"]["t"].size]
    if not with_xyz:
        return None

    def path(series, names):
        n = series["t"].size
        step = max(1, int(math.ceil(n / PATH_POINTS)))
        idx = np.arange(0, n, step)
        if idx[-1] != n - 1:
            idx = np.append(idx, n - 1)  # the last point: where a diverged run stopped
        return [series[c][idx] for c in names] + [series["t"][idx]]

    ref_run = max(with_xyz, key=lambda r: r["series"]["t"].size)
    ref = path(ref_run["series"], ("x_ref", "y_ref", "z_ref")) \
        if all(c in ref_run["series"] for c in ("x_ref", "y_ref", "z_ref")) else None
    paths = {r["name"]: path(r["series"], ("x", "y", "z")) for r in with_xyz}
    box = [_box(([ref[k]] if ref else []) + [paths[r["name"]][k] for r in with_xyz
                                            if not r["diverged"]],
                [paths[r["name"]][k] for r in with_xyz if r["diverged"]]) for k in range(3)]
    # Each path: x, y, z and the sample times (for the time cursor's marker).
    return {"box": box,
            "reference": [_b64(v) for v in ref] if ref else None,
            "runs": {name: [_b64(v) for v in xyzt] for name, xyzt in paths.items()}}


def payload(runs: list, onset, zoom, duration) -> dict:
    """The page's data. runs: [{"name", "law", "diverged", "divergence_time", "color",
    "dash", "series": {column: array} or None}] in metrics.json order."""
    runs_with = [r for r in runs if r["series"] is not None and r["series"]["t"].size]
    longest = max(runs_with, key=lambda r: r["series"]["t"].size, default=None)
    n = longest["series"]["t"].size if longest else 0
    size, count = bucket_layout(n)
    charts = []
    for group, chart_list in _charts(runs_with):
        out_charts = []
        for title, lines in chart_list:
            out_charts.append({"title": title, "lines": [
                {"run": r["name"] if r is not None else None, "label": label,
                 "reference": reference,
                 "values": _b64(decimate_minmax((r or longest)["series"][column], size, count))}
                for r, column, label, reference in lines]})
        charts.append({"title": group, "charts": out_charts})
    return {
        "time": _b64(decimate_time(longest["series"]["t"], size, count)) if longest else "",
        "decimated": size > 1, "samples": n, "bucket": size,
        "onset": onset, "zoom": list(zoom), "duration": duration,
        "runs": [{k: r[k] for k in ("name", "law", "diverged", "divergence_time", "color",
                                    "dash")} | {"has_data": r in runs_with} for r in runs],
        "groups": charts,
        "trajectory": _trajectory(runs_with),
    }
