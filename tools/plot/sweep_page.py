"""report.md and the interactive report.html of a quadsmc sweep folder (samples.csv +
summary.json, loaded and checked by sweep_data.py; numpy, no matplotlib).

The page opens on the answer: per controller, how many samples completed and what ended the
others (and when); then the paired comparison's verdicts, which controller wins each `compare`
metric and its win fraction with a Wilson 95 % interval. Below: per main metric a histogram of
the completed runs (one series per controller, toggled on and off), the divergence times, the
paired win bars, the metric statistics of summary.json and the sweep's settings.
"""

from __future__ import annotations

import html
import math

import numpy as np

import page
import report
import sweep_data
from report import Heading, Interactive, Para, Section, Table

# Bins of a histogram: twice the square root of the largest controller's count (the controllers
# share the bins, so each one's values cover only part of them), within these bounds.
MIN_BINS, MAX_BINS = 8, 40
Z95 = 1.959963984540054  # the standard normal's 97.5 % quantile
TIE_COLOR = "#dddddd"
REASON_TEXT = {"non_finite_state": "non-finite state", "attitude_limit": "attitude limit",
               "position_limit": "position limit"}


def wilson(k: int, n: int, z: float = Z95):
    """The Wilson score interval of a proportion k/n; None when n is 0."""
    if n <= 0:
        return None
    p = k / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def bin_count(n: int) -> int:
    return int(min(MAX_BINS, max(MIN_BINS, math.ceil(2.0 * math.sqrt(max(n, 1))))))


def histogram(values: dict, log=None) -> dict:
    """Common bins for every controller's finite values and the counts in each.

    values: {controller: array}. Bins are logarithmic (log None: when every value is positive
    and the largest exceeds the smallest by more than sweep_data.SPREAD_FOR_LOG, the figures'
    rule), else linear, from the smallest to the largest value; each bin holds
    edges[k] <= v < edges[k+1], the last one its upper edge too. Returns {"edges", "log",
    "counts": {controller: [int]}}; no edges when no controller has a finite value.
    """
    finite = {c: np.asarray(v, dtype=np.float64)[np.isfinite(v)] for c, v in values.items()}
    every = np.concatenate(list(finite.values())) if finite else np.array([])
    if every.size == 0:
        return {"edges": [], "log": False, "counts": {c: [] for c in values}}
    lo, hi = float(every.min()), float(every.max())
    if log is None:
        log = lo > 0.0 and hi > sweep_data.SPREAD_FOR_LOG * lo
    n = bin_count(max(v.size for v in finite.values()))
    if hi == lo:  # one value: one bin around it
        pad = 0.05 * abs(lo) if lo != 0.0 else 0.5
        edges = np.array([lo - pad, hi + pad]) if not log else np.array([lo / 1.1, hi * 1.1])
    elif log:
        edges = np.logspace(math.log10(lo), math.log10(hi), n + 1)
    else:
        edges = np.linspace(lo, hi, n + 1)
    edges[0], edges[-1] = min(edges[0], lo), max(edges[-1], hi)  # no value lost to rounding
    counts = {c: np.histogram(v, bins=edges)[0].astype(int).tolist() for c, v in finite.items()}
    return {"edges": edges.tolist(), "log": bool(log), "counts": counts}


def verdict(p: dict, samples: int) -> dict:
    """The paired comparison of one summary.json `paired` entry.

    The winner has more wins; it is clear when the Wilson 95 % interval of its share of the
    decided samples (wins of either, ties left out) lies above one half. The win fraction is
    over all samples (summary.json's a_win_rate / b_win_rate) with its own Wilson interval.
    """
    a, b, wa, wb = p["a"], p["b"], int(p["a_wins"]), int(p["b_wins"])
    if wa == wb:
        return {"winner": None, "clear": False, "wins": wa, "fraction": wa / samples if samples
                else None, "ci": wilson(wa, samples), "text": "tie" if wa else "all ties"}
    winner, wins = (a, wa) if wa > wb else (b, wb)
    decided = wilson(wins, wa + wb)
    clear = decided is not None and decided[0] > 0.5
    return {"winner": winner, "clear": clear, "wins": wins, "fraction": wins / samples,
            "ci": wilson(wins, samples),
            "text": f"{winner} wins" if clear else f"{winner} ahead, not clear"}


def _pct(x) -> str:
    return "–" if x is None else f"{100.0 * x:.0f} %"


def _ci(ci) -> str:
    return "–" if ci is None else f"{100.0 * ci[0]:.0f}–{100.0 * ci[1]:.0f} %"


def divergence_times(data: sweep_data.SweepData, c: str) -> np.ndarray:
    ends = data.samples.end_time[c] if data.samples.end_time else np.array([])
    return ends[~data.samples.status[c]] if ends.size else ends


def completion_rows(data: sweep_data.SweepData) -> tuple:
    rows = []
    for k, c in enumerate(data.controllers):
        entry = data.summary["controllers"][k]
        done = int(data.samples.status[c].sum())
        times = divergence_times(data, c)
        when = "–" if times.size == 0 else (
            f"{np.median(times):.3g} ({times.min():.3g}–{times.max():.3g})")
        rows.append((f"**{c}**", str(data.count), str(done),
                     f"{_pct(done / data.count if data.count else None)} "
                     f"({_ci(entry.get('completion_rate_ci95'))})",
                     str(data.count - done),
                     *(str(entry["divergences"].get(r, 0)) for r in REASON_TEXT), when))
    return tuple(rows)


def verdict_rows(data: sweep_data.SweepData) -> tuple:
    rows = []
    for p in data.summary["paired"]:
        v = verdict(p, data.count)
        text = f"**{v['text']}**" if v["clear"] else v["text"]
        rows.append((f"`{p['metric']}`", f"{p['a']} vs {p['b']}", text,
                     f"{p['a_wins']} / {p['ties']} / {p['b_wins']}",
                     f"{_pct(v['fraction'])} ({_ci(v['ci'])})"))
    return tuple(rows)


def answer_blocks(data: sweep_data.SweepData) -> list:
    s = data.summary
    varied = ", ".join(f"`{p['key']}`" for p in s.get("parameters", [])) or "nothing"
    blocks = [Heading(2, "Answer"),
              Para(f"{data.count} samples (seed {s.get('seed')}) of {len(data.controllers)} "
                   f"controllers; varied: {varied}. A diverged run has no metrics: it is counted "
                   "here and loses every paired comparison to a completed one."),
              Table(("controller", "samples", "completed", "completion (95 % CI)", "diverged",
                     *REASON_TEXT.values(), "diverged at [s]: median (range)"),
                    completion_rows(data), "lrrrrrrrr")]
    if s["paired"]:
        blocks += [Para("**Paired comparison**, sample by sample on the same samples, lower is "
                        "better. The leader wins when the Wilson 95 % interval of its share of "
                        "the samples that were not ties lies above one half; the win fraction is "
                        "over all samples."),
                   Table(("metric", "pair", "verdict", "wins a / ties / b",
                          "win fraction (95 % CI)"), verdict_rows(data), "lllrr")]
    return blocks


def statistics_blocks(data: sweep_data.SweepData) -> list:
    rows = []
    for m in data.metrics:
        unit = sweep_data.metric_unit(m)
        for c in data.controllers:
            st = data.stats(c, m)
            ci = st.get("median_ci95")
            ci_text = (f" ({report.fmt(ci[0])}–{report.fmt(ci[1])})"
                       if isinstance(ci, list) and None not in ci else "")
            rows.append((f"`{m}` [{unit}]", c, str(st.get("n")), str(st.get("missing")),
                         report.fmt(st.get("median")) + ci_text, report.fmt(st.get("p5")),
                         report.fmt(st.get("p95"))))
    return [Heading(2, "Metric statistics"),
            Para("Over the completed runs of each controller (summary.json; `missing`: completed "
                 "runs without a value, a z step that never settled); type-7 quantiles, the "
                 "median's bootstrap 95 % interval in brackets."),
            Table(("metric", "controller", "n", "missing", "median (95 % CI)", "p5", "p95"),
                  tuple(rows), "llrrrrr")]


def settings_blocks(data: sweep_data.SweepData) -> list:
    s = data.summary
    boot = s.get("bootstrap") or {}
    rows = [("scenario", str(s.get("scenario"))), ("sweep hash", f"`{s.get('sweep_hash')}`"),
            ("samples", str(s.get("samples"))), ("seed", str(s.get("seed"))),
            ("bootstrap", f"{boot.get('resamples')} resamples, {boot.get('method')}, "
                          f"confidence {boot.get('confidence')}"),
            ("quantiles", str(s.get("quantiles"))),
            ("compare", ", ".join(f"`{m}`" for m in s.get("compare", [])))]
    params = tuple((f"`{p.get('key')}`", str(p.get("distribution")),
                    ", ".join(f"{k} = {v}" for k, v in p.items()
                              if k not in ("key", "distribution")))
                   for p in s.get("parameters", []))
    blocks = [Heading(2, "Settings"), Table(("setting", "value"), tuple(rows))]
    if params:
        blocks.append(Table(("varied key", "distribution", "parameters"), params))
    return blocks


def win_bars_html(data: sweep_data.SweepData) -> str:
    """The paired win bars: per pair and compare metric, the share of samples each side wins
    and the ties, as plain HTML (widths in per cent of the samples)."""
    if not data.summary["paired"] or not data.count:
        return ""
    out = ['<h3>Paired wins (share of all samples)</h3>', '<div class="winbars">']
    for p in data.summary["paired"]:
        a, b = p["a"], p["b"]
        parts = ((p["a_wins"], data.styles[a].color, f"{a} wins", "seg"),
                 (p["ties"], TIE_COLOR, "ties", "seg tie"),
                 (p["b_wins"], data.styles[b].color, f"{b} wins", "seg"))
        segs = "".join(
            f'<span class="{cls}" style="width:{100.0 * n / data.count:.3f}%;background:{col}" '
            f'title="{html.escape(what)}: {n}">{n if n else ""}</span>'
            for n, col, what, cls in parts)
        out.append(f'<div class="winbar" data-pair="{html.escape(a)}/{html.escape(b)}">'
                   f'<span class="label">{html.escape(p["metric"])}: {html.escape(a)} vs '
                   f'{html.escape(b)}</span><span class="bar">{segs}</span></div>')
    out.append("</div>")
    return "\n".join(out)


def payload(data: sweep_data.SweepData) -> dict:
    """The page's data: the controllers, a histogram per main metric, the divergence times."""
    metrics = []
    # Grouped by metric window (the page's headings), axes in the order x y z roll pitch yaw.
    ordered = [m for w in sweep_data.windows(data.metrics)
               for m in sorted((m for m in data.metrics if sweep_data.window_of(m) == w),
                               key=sweep_data.panel_order)]
    for m in ordered:
        h = histogram({c: data.completed(c, m) for c in data.controllers})
        metrics.append({"name": m, "unit": sweep_data.metric_unit(m), **h,
                        "missing": {c: int(data.samples.status[c].sum()) -
                                    int(data.completed(c, m).size) for c in data.controllers}})
    times = {c: divergence_times(data, c) for c in data.controllers}
    divergence = histogram(times, log=False) if any(t.size for t in times.values()) else None
    return {"samples": data.count,
            "controllers": [{"name": c, "color": data.styles[c].color,
                             "completed": int(data.samples.status[c].sum())}
                            for c in data.controllers],
            "metrics": metrics, "divergence": divergence}


def build_blocks(data: sweep_data.SweepData, interactive: Interactive) -> list:
    return ([Heading(1, f"quadsmc sweep report: {data.summary.get('scenario')}"),
             Section("answer", tuple(answer_blocks(data))), interactive]
            + statistics_blocks(data) + settings_blocks(data)
            + [Para("Written by tools/plot/quadsmc_plot.py from samples.csv and summary.json "
                    "(docs/sweeps.md: the columns, the statistics and the paired win rates).")])


def write(outdir: str, data: sweep_data.SweepData, warn) -> list:
    """OUTDIR/report.md and OUTDIR/report.html; returns their paths."""
    body = ('<div id="controls"></div><div id="charts"></div>' + win_bars_html(data))
    block = page.interactive_block(
        "interactive", "Distributions (interactive)", body, payload(data), "sweep.js",
        "The interactive distributions are in report.html (open it in a browser).", warn)
    return report.write_documents(outdir, build_blocks(data, block),
                                  f"quadsmc sweep report: {data.summary.get('scenario')}")
