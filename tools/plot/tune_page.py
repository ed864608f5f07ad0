"""report.md and the interactive report.html of a quadsmc tune folder (tune.json +
<controller>/history.csv, loaded by tune_data.py; numpy, no matplotlib).

The page opens on the answer: the controllers ranked by their best cost, with the start
(before) and best (after) costs and the comparison flights of tune.json. Below: the convergence
(the running minimum of the cost against the evaluation, per controller, logarithmic when every
cost is positive) and every evaluation's cost, controllers toggled on and off; the best gains,
the constraint rejections and divergences, and the tuning's settings.
"""

from __future__ import annotations

import numpy as np

import interactive
import outdir_io
import page
import plot_style
import report
import tune_data
from report import Heading, Interactive, Para, Section, Table

# Evaluations shown per line at most: a longer history keeps each bucket's minimum and maximum
# (interactive.decimate_minmax), so the best candidates and the worst ones stay visible.
DISPLAY_BUCKETS = 1000


def ok_mask(h: tune_data.ControllerHistory, penalty: float) -> np.ndarray:
    """The evaluations that flew and cost less than the penalty (the others cost the penalty
    or more, docs/tuning.md "Cost")."""
    return ~h.failed & np.isfinite(h.cost) & (h.cost < penalty)


def running_min(cost: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """The best cost so far at each evaluation over the ok ones; nan before the first."""
    best = np.minimum.accumulate(np.where(ok, cost, np.inf)) if cost.size else cost
    return np.where(np.isfinite(best), best, np.nan)


def _nums(values) -> list:
    """A JSON list: nan and inf as null (the page draws a gap)."""
    return [float(v) if np.isfinite(v) else None for v in values]


def _cost(entry) -> float | None:
    if isinstance(entry, dict):
        return outdir_io.number_or_none(entry.get("cost"))
    return None


def ranked(data: tune_data.TuneData) -> list:
    """tune.json's controllers by their best cost, lowest first; none found last."""
    entries = data.summary.get("controllers", [])
    best = [_cost(c.get("best")) for c in entries]
    order = sorted(range(len(entries)),
                   key=lambda k: (best[k] is None, best[k] if best[k] is not None else 0.0, k))
    return [entries[k] for k in order]


def _flight(c: dict, which: str) -> str:
    f = (c.get("comparison") or {}).get(which)
    if not isinstance(f, dict):
        return "–"
    if f.get("status") == "completed":
        return "completed"
    return f"diverged at {report.fmt(f.get('end_time'), 4)} s ({f.get('reason')})"


def answer_blocks(data: tune_data.TuneData) -> list:
    rows = []
    for rank, c in enumerate(ranked(data), start=1):
        start, best = _cost(c.get("start")), _cost(c.get("best"))
        gain = f"{start / best:.3g}×" if start and best else "–"
        b = c.get("best") or {}
        diverged = sum(int(v) for v in (c.get("diverged_flights") or {}).values())
        rejected = sum(int(v) for v in (c.get("rejected") or {}).values())
        rows.append((str(rank), f"**{c.get('name')}**", report.fmt(start),
                     f"**{report.fmt(best)}**" if best is not None else "none found", gain,
                     str(b.get("evaluation", "–")), str(c.get("evaluations", "–")),
                     str(diverged), str(rejected), str(c.get("invalid", 0)),
                     f"{_flight(c, 'start')} → {_flight(c, 'tuned')}"))
    s = data.summary
    objective = " + ".join(f"{o.get('weight')} × `{o.get('metric')}`"
                           for o in s.get("objective", [])) or "?"
    return [Heading(2, "Answer"),
            Para(f"{s.get('algorithm')}, budget {s.get('budget')} evaluations per controller, "
                 f"seed {s.get('seed')}; cost = {objective} (lower is better; a candidate that "
                 f"diverged, was rejected or invalid costs the penalty, {data.penalty:g},"
                 " or more)."),
            Table(("rank", "controller", "start cost (before)", "best cost (after)", "better by",
                   "best at evaluation", "evaluations", "diverged flights", "rejected",
                   "invalid", "comparison flight: start → tuned"), tuple(rows),
                  "rlrrrrrrrrl")]


def gains_blocks(data: tune_data.TuneData) -> list:
    rows = []
    for c in ranked(data):
        start = (c.get("start") or {}).get("gains") or {}
        best = (c.get("best") or {}).get("gains") or {}
        for key in best or start:
            s_v = outdir_io.number_or_none(start.get(key))
            b_v = outdir_io.number_or_none(best.get(key))
            ratio = f"{b_v / s_v:.3g}" if s_v and b_v is not None else "–"
            rows.append((c.get("name"), f"`{key}`", report.fmt(s_v, 4), report.fmt(b_v, 4),
                         ratio))
    if not rows:
        return []
    return [Heading(2, "Best gains"),
            Para("The gains of the best candidate (tuned.toml flies them) against the start."),
            Table(("controller", "gain", "start", "best", "best / start"), tuple(rows),
                  "llrrr")]


def failure_blocks(data: tune_data.TuneData) -> list:
    names = []
    for c in data.summary.get("controllers", []):
        for k in (c.get("rejected") or {}):
            if k not in names:
                names.append(k)
    reasons = []
    for c in data.summary.get("controllers", []):
        for k in (c.get("diverged_flights") or {}):
            if k not in reasons:
                reasons.append(k)
    rows = tuple((c.get("name"), *(str((c.get("rejected") or {}).get(k, 0)) for k in names),
                  *(str((c.get("diverged_flights") or {}).get(k, 0)) for k in reasons),
                  str(c.get("invalid", 0)), str(c.get("cut_to_penalty", 0)))
                 for c in data.summary.get("controllers", []))
    header = ("controller", *(f"rejected: `{k}`" for k in names),
              *(f"diverged: {k.replace('_', ' ')}" for k in reasons), "invalid",
              "cut to penalty")
    return [Heading(2, "Constraint rejections and divergences"),
            Para("Candidates each constraint rejected before flying, flights that diverged (by "
                 "reason), invalid candidates, and costs cut to the penalty (tune.json)."),
            Table(header, rows, "l" + "r" * (len(header) - 1))]


def settings_blocks(data: tune_data.TuneData) -> list:
    s = data.summary
    rows = [(k, f"`{s.get(k)}`" if k == "tune_hash" else str(s.get(k)))
            for k in ("scenario", "tune_hash", "algorithm", "budget", "seed", "samples",
                      "statistic", "level", "penalty", "libraries") if k in s]
    constraints = s.get("constraints") or []
    rows.append(("constraints", "; ".join(str(c) for c in constraints) if constraints
                 else "none"))
    return [Heading(2, "Settings"), Table(("setting", "value"), tuple(rows))]


def payload(data: tune_data.TuneData) -> dict:
    """The page's data: per controller its running minimum and each evaluation's cost on one
    evaluation axis (nan where an evaluation failed or the history is shorter), min/max
    decimated when longer than DISPLAY_BUCKETS buckets."""
    styles = plot_style.assign_styles([(h.name, h.name) for h in data.controllers])
    n = max((h.cost.size for h in data.controllers), default=0)
    size, count = interactive.bucket_layout(n, DISPLAY_BUCKETS)
    evaluation = np.arange(n, dtype=np.float64)
    oks = {h.name: ok_mask(h, data.penalty) for h in data.controllers}
    flown = np.concatenate([h.cost[oks[h.name]] for h in data.controllers]) \
        if data.controllers else np.array([])
    lines = []
    for h in data.controllers:
        ok = oks[h.name]
        cost = np.full(n, np.nan)
        cost[:h.cost.size] = np.where(ok, h.cost, np.nan)
        best = np.full(n, np.nan)
        best[:h.cost.size] = running_min(h.cost, ok)
        lines.append({"name": h.name, "color": styles[h.name].color,
                      "evaluations": int(h.cost.size), "failed": int((~ok).sum()),
                      "best": _nums(interactive.decimate_minmax(best, size, count)),
                      "cost": _nums(interactive.decimate_minmax(cost, size, count))})
    return {"evaluation": _nums(interactive.decimate_time(evaluation, size, count)),
            "decimated": size > 1, "bucket": size,
            "log": bool(flown.size) and bool(np.all(flown > 0.0)),
            "penalty": data.penalty, "controllers": lines}


def build_blocks(data: tune_data.TuneData, interactive_block: Interactive) -> list:
    title = f"quadsmc tune report: {data.summary.get('scenario')}"
    return ([Heading(1, title), Section("answer", tuple(answer_blocks(data))),
             interactive_block]
            + gains_blocks(data) + failure_blocks(data) + settings_blocks(data)
            + [Para("Written by tools/plot/quadsmc_plot.py from tune.json and each controller's "
                    "history.csv (docs/tuning.md, \"Outputs\").")])


def write(outdir: str, data: tune_data.TuneData, warn) -> list:
    """OUTDIR/report.md and OUTDIR/report.html; returns their paths."""
    block = page.interactive_block(
        "interactive", "Convergence (interactive)",
        '<div id="controls"></div><div id="charts"></div>', payload(data), "tune.js",
        "The interactive convergence plots are in report.html (open it in a browser).", warn)
    return report.write_documents(outdir, build_blocks(data, block),
                                  f"quadsmc tune report: {data.summary.get('scenario')}")
