"""report.md and a self-contained report.html for one quadsmc output folder (standard library).

Both documents are rendered from the same list of blocks (heading, paragraph, table, figure,
preformatted text), so they always say the same thing; the HTML adds the interactive time
series (interactive.py) where the Markdown points to it. They open on the answer: the claims'
verdicts, which controller diverged and when, and the ranking; the settings come last. The
HTML embeds the static figures (when drawn) as base64 data URIs and the charting library inline,
and loads nothing from elsewhere: it opens offline. Nothing time-dependent is written, so the
report of a given output folder is byte-identical from run to run.
"""

from __future__ import annotations

import base64
import html
import json
import math
import os
import re
from dataclasses import dataclass

import claims as claims_mod
import outdir_io
import spec_options

PAPER = ("Kim, Ahn, Chung, You, \"Quadrotor Position and Attitude Tracking Using Advanced "
         "Second-Order Sliding Mode Control for Disturbance\", Mathematics 2023, 11(23), 4786, "
         "doi 10.3390/math11234786")

AXIS_UNITS = {"x": "m", "y": "m", "z": "m", "roll": "rad", "pitch": "rad", "yaw": "rad"}
INPUT_UNITS = {"u1": "N", "u2": "N", "u3": "N", "u4": "N m"}
WINDOW_ORDER = ("whole", "before_disturbance", "after_disturbance")


# ---------------------------------------------------------------------------------------------
# Blocks


@dataclass(frozen=True)
class Heading:
    level: int
    text: str


@dataclass(frozen=True)
class Para:
    text: str  # inline markup: **bold**, `code`


@dataclass(frozen=True)
class Table:
    header: tuple
    rows: tuple  # tuples of cell texts (inline markup allowed)
    align: str = ""  # one of "l", "r" per column; default left


@dataclass(frozen=True)
class Figure:
    name: str
    caption: str
    relpath: str | None  # figures/<name>.png relative to the report; None when not drawn
    abspath: str | None


@dataclass(frozen=True)
class Pre:
    text: str


@dataclass(frozen=True)
class Section:
    id: str  # the HTML element's id (the browser test finds the verdicts by it)
    blocks: tuple


@dataclass(frozen=True)
class Interactive:
    html: str | None  # the interactive section (page.section_html); None: not written
    note: str  # what the Markdown says in its place


def fmt(value, digits: int = 3) -> str:
    v = outdir_io.number_or_none(value)
    return "–" if v is None else f"{v:.{digits}g}"


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def to_markdown(blocks: list) -> str:
    return "\n".join(_markdown_lines(blocks))


def _markdown_lines(blocks) -> list:
    out = []
    for b in blocks:
        if isinstance(b, Section):
            out += _markdown_lines(b.blocks)
            continue
        if isinstance(b, Heading):
            out.append("#" * b.level + " " + b.text)
        elif isinstance(b, Para):
            out.append(b.text)
        elif isinstance(b, Table):
            align = b.align or "l" * len(b.header)
            out.append("| " + " | ".join(_md_cell(h) for h in b.header) + " |")
            out.append("|" + "|".join("---:" if a == "r" else "---" for a in align) + "|")
            for row in b.rows:
                out.append("| " + " | ".join(_md_cell(c) for c in row) + " |")
        elif isinstance(b, Figure):
            if b.relpath:
                out.append(f"![{b.name}]({b.relpath})\n\n*{b.name}*: {b.caption}")
            else:
                out.append(f"*{b.name}*: not drawn (see the message of the plot step).")
        elif isinstance(b, Pre):
            out.append("```\n" + b.text.rstrip("\n") + "\n```")
        elif isinstance(b, Interactive):
            out.append(b.note)
        out.append("")
    return out


def _inline_html(text: str) -> str:
    text = html.escape(text, quote=False)
    text = re.sub(r"`([^`]+)`", r"<code>\1</code>", text)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", text)


def _data_uri(path: str) -> str:
    kind = {"png": "image/png", "svg": "image/svg+xml"}[path.rsplit(".", 1)[-1]]
    with open(path, "rb") as f:
        return f"data:{kind};base64," + base64.b64encode(f.read()).decode("ascii")


CSS = """
body { font-family: "DejaVu Sans", Arial, sans-serif; max-width: 80em; margin: 1em auto;
       padding: 0 1em; color: #222; line-height: 1.35; }
h1 { font-size: 1.4em; margin: 0.3em 0; }
h2 { font-size: 1.2em; margin: 1.2em 0 0.4em 0; }
#answer table { font-size: 0.85em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.5em; vertical-align: top; }
th { background: #f0f0f0; }
td.r { text-align: right; font-variant-numeric: tabular-nums; }
figure { margin: 1.5em 0; }
figure img { max-width: 100%; border: 1px solid #ddd; }
figcaption { font-size: 0.9em; color: #444; }
code, pre { font-family: "DejaVu Sans Mono", monospace; font-size: 0.9em; }
pre { background: #f6f6f6; padding: 0.6em; overflow-x: auto; }
.verdict-reproduced { color: #006d2c; font-weight: bold; }
.verdict-not-reproduced { color: #b30000; font-weight: bold; }
.verdict-not-applicable { color: #666; font-weight: bold; }
"""


def to_html(blocks: list, title: str) -> str:
    out = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
           '<meta name="viewport" content="width=device-width, initial-scale=1">',
           f"<title>{html.escape(title)}</title>", f"<style>{CSS}</style>", "</head>", "<body>"]
    out += _html_lines(blocks)
    out += ["</body>", "</html>", ""]
    return "\n".join(out)


def _html_lines(blocks) -> list:
    out = []
    for b in blocks:
        if isinstance(b, Section):
            out += [f'<section id="{b.id}">'] + _html_lines(b.blocks) + ["</section>"]
        elif isinstance(b, Heading):
            out.append(f"<h{b.level}>{_inline_html(b.text)}</h{b.level}>")
        elif isinstance(b, Para):
            out.append(f"<p>{_inline_html(b.text)}</p>")
        elif isinstance(b, Table):
            align = b.align or "l" * len(b.header)
            out.append("<table>")
            out.append("<tr>" + "".join(f"<th>{_inline_html(h)}</th>" for h in b.header) + "</tr>")
            for row in b.rows:
                cells = []
                for a, c in zip(align, row):
                    cls = ' class="r"' if a == "r" else ""
                    inner = _inline_html(c)
                    for verdict in (claims_mod.REPRODUCED, claims_mod.NOT_REPRODUCED,
                                    claims_mod.NOT_APPLICABLE):
                        if c == f"**{verdict}**":
                            slug = verdict.replace(" ", "-")
                            inner = f'<span class="verdict-{slug}">{html.escape(verdict)}</span>'
                    cells.append(f"<td{cls}>{inner}</td>")
                out.append("<tr>" + "".join(cells) + "</tr>")
            out.append("</table>")
        elif isinstance(b, Figure):
            out.append("<figure>")
            if b.abspath:
                out.append(f'<img alt="{html.escape(b.name)}" src="{_data_uri(b.abspath)}">')
                out.append(f"<figcaption><strong>{html.escape(b.name)}</strong>: "
                           f"{_inline_html(b.caption)}</figcaption>")
            else:
                out.append(f"<figcaption><strong>{html.escape(b.name)}</strong>: not drawn "
                           "(see the message of the plot step).</figcaption>")
            out.append("</figure>")
        elif isinstance(b, Pre):
            out.append(f"<pre>{html.escape(b.text)}</pre>")
        elif isinstance(b, Interactive):
            out.append(b.html if b.html is not None else f"<p>{_inline_html(b.note)}</p>")
    return out


# ---------------------------------------------------------------------------------------------
# Content


def _flatten(value, prefix: str = "") -> list:
    """[(dotted key, value)] of a nested JSON object, lists kept whole (as JSON)."""
    if isinstance(value, dict):
        items = []
        for k in sorted(value):
            items += _flatten(value[k], f"{prefix}.{k}" if prefix else str(k))
        return items
    return [(prefix, value)]


def _run_status(run: dict) -> str:
    if run.get("status") == "completed":
        return "completed"
    div = run.get("divergence")
    if isinstance(div, dict):
        message = div.get("message")
        if isinstance(message, str) and message:
            return message
        t, reason = fmt(div.get("time"), 6), div.get("reason", "?")
        return f"diverged at t = {t} s ({reason})"
    return "diverged"


def scenario_blocks(metrics: dict, manifest: dict) -> list:
    runs = metrics["runs"]
    name = metrics.get("scenario") or manifest.get("scenario_name") or "?"
    onset = outdir_io.disturbance_onset(metrics)
    rows = [("scenario", f"`{name}`")]
    for key, label in (("scenario_hash", "scenario hash"), ("quadsmc_version", "quadsmc version"),
                       ("git_commit", "git commit")):
        if isinstance(manifest.get(key), (str, int, float)) and manifest.get(key) != "":
            rows.append((label, f"`{manifest[key]}`"))
    rows.append(("duration", f"{fmt(metrics.get('duration'), 6)} s"))
    rows.append(("integration step h", f"{fmt(metrics.get('step'), 6)} s"))
    rows.append(("disturbance onset", "none" if onset is None else f"{onset:g} s"))
    for run in runs:
        rows.append((f"controller `{run['controller']}`",
                     f"law {run['law']}; {_run_status(run)}"))
    return [Heading(2, "Scenario"), Table(("item", "value"), tuple(rows))]


def options_blocks(manifest: dict) -> list:
    rows, _ = spec_options.classify(manifest.get("options"))
    differ = [r for r in rows if r.relation == spec_options.DIFFERS]
    silent = [r for r in rows if r.relation == spec_options.SILENT]
    blocks = [Heading(2, "Options and the paper's literal text (docs/model.md §13)")]
    if not isinstance(manifest.get("options"), dict):
        blocks.append(Para("manifest.json has no \"options\": the options in force are unknown."))
        return blocks

    def table(selected):
        return Table(("§13", "item", "paper's literal text", "default", "in force"),
                     tuple((str(r.item.number), r.item.item, r.item.paper_literal,
                            r.item.spec_default,
                            "; ".join(f"`{k}` = {v}" for k, v in r.in_force))
                           for r in selected))

    blocks.append(Para(f"{len(differ)} option(s) in force differ from what the paper's text "
                       "literally says (mostly because the literal reading is a typo or breaks "
                       "the loop; the reason for each is in docs/model.md §2-§11):"))
    if differ:
        blocks.append(table(differ))
    blocks.append(Para(f"{len(silent)} option(s) set what the paper does not state (a choice):"))
    if silent:
        blocks.append(table(silent))
    literal = [r for r in rows if r.relation == spec_options.LITERAL]
    if literal:
        blocks.append(Para("As the paper's text: " + "; ".join(
            f"§13.{r.item.number} {r.item.item}" for r in literal) + "."))
    unknown = [r for r in rows if r.relation == spec_options.UNKNOWN]
    if unknown:
        blocks.append(Para("Not recorded in manifest.json: " + "; ".join(
            f"§13.{r.item.number} {r.item.item}" for r in unknown) + "."))
    return blocks


def claims_blocks(claim_list: list) -> list:
    rows = tuple((c.key, f"{c.statement} ({c.source})", c.rule, f"**{c.verdict}**", c.evidence)
                 for c in claim_list)
    counts = {v: sum(c.verdict == v for c in claim_list)
              for v in (claims_mod.REPRODUCED, claims_mod.NOT_REPRODUCED,
                        claims_mod.NOT_APPLICABLE)}
    summary = ", ".join(f"{n} {v}" for v, n in counts.items())
    return [Heading(2, "Claims of the paper"),
            Para(f"The paper's conclusions (Section 5 and Conclusions), each judged by the rule "
                 f"shown on this run's metrics.json ({summary})."),
            Table(("#", "claim (paper)", "rule", "verdict", "evidence"), rows)]


def _window_names(runs: list) -> list:
    names = []
    for run in runs:
        for w in run.get("windows", []) or []:
            if isinstance(w, dict) and isinstance(w.get("name"), str) and w["name"] not in names:
                names.append(w["name"])
    order = {n: i for i, n in enumerate(WINDOW_ORDER)}
    return sorted(names, key=lambda n: (order.get(n, len(order)), names.index(n)))


def _best_marks(values: list) -> list:
    """Cell texts with the lowest value (of complete windows) in bold."""
    valid = [v for v, ok in values if v is not None and ok]
    best = min(valid) if len(valid) > 1 else None
    cells = []
    for v, ok in values:
        text = fmt(v) + ("" if ok else " †")
        cells.append(f"**{text}**" if best is not None and v == best and ok else text)
    return cells


INPUT_STATS = ("total_variation_rate", "hf_power_share")


def _input_header(u: str, stat: str) -> str:
    if stat == "total_variation_rate":
        return f"{u} TV rate [{INPUT_UNITS[u]}/s]"
    return f"{u} hf share"


def metrics_blocks(metrics: dict) -> list:
    runs = metrics["runs"]
    blocks = [Heading(2, "Metrics"),
              Para("Errors are actual minus reference (the attitude reference is the desired "
                   "angle). Chattering: TV rate is the total variation of the input per second, "
                   "hf share the part of its AC power above the high-frequency cutoff. The "
                   "lowest value of each column is in bold; † marks a window the run did not "
                   "complete (it diverged inside it or before it).")]
    for wname in _window_names(runs):
        present = [(run, outdir_io.window(run, wname)) for run in runs]
        present = [(run, w) for run, w in present if w is not None]
        if not present:
            continue
        span = {run["controller"]: f"{fmt(w.get('t_start'), 6)}-{fmt(w.get('t_end'), 6)}"
                for run, w in present}
        done = [claims_mod.window_complete(run, w) for run, w in present]
        rmse = {}
        for a in outdir_io.AXES:
            values = [outdir_io.number_or_none(((w.get("axes") or {}).get(a) or {}).get("rmse"))
                      for _, w in present]
            rmse[a] = _best_marks(list(zip(values, done)))
        rows = tuple((run["controller"], span[run["controller"]])
                     + tuple(rmse[a][i] for a in outdir_io.AXES)
                     for i, (run, _) in enumerate(present))
        header = ("controller", "t [s]") + tuple(f"{a} [{AXIS_UNITS[a]}]"
                                                 for a in outdir_io.AXES)
        blocks += [Heading(3, f"Window {wname}: RMSE"), Table(header, rows, "ll" + "r" * 6)]
        cols = {}
        for u in outdir_io.INPUTS:
            for stat in INPUT_STATS:
                values = [outdir_io.number_or_none(
                    ((w.get("inputs") or {}).get(u) or {}).get(stat)) for _, w in present]
                cols[(u, stat)] = _best_marks(list(zip(values, done)))
        rows = tuple((run["controller"],) + tuple(cols[(u, stat)][i] for u in outdir_io.INPUTS
                                                  for stat in INPUT_STATS)
                     for i, (run, _) in enumerate(present))
        header = ("controller",) + tuple(_input_header(u, stat) for u in outdir_io.INPUTS
                                         for stat in INPUT_STATS)
        blocks += [Heading(3, f"Window {wname}: inputs (chattering)"),
                   Table(header, rows, "l" + "r" * 8)]
    rows = []
    for run in runs:
        step = run.get("z_step") if isinstance(run.get("z_step"), dict) else {}
        if step.get("applicable") is not True:
            rows.append((run["controller"], "not applicable", "–", "–"))
            continue
        settled = "yes" if step.get("settled") is True else "no"
        rows.append((run["controller"], settled, fmt(step.get("settling_time")),
                     fmt(step.get("overshoot_percent"))))
    blocks += [Heading(3, "z step"),
               Table(("controller", "settled", "settling time [s after the step]",
                      "overshoot [%]"), tuple(rows), "llrr")]
    return blocks


def figure_blocks(figure_specs, figures_dir: str, report_dir: str) -> list:
    blocks = [Heading(2, "Figures")]
    for name, caption in figure_specs:
        found = None
        for ext in ("png", "svg"):
            path = os.path.join(figures_dir, f"{name}.{ext}")
            if os.path.exists(path):
                found = path
                break
        rel = os.path.relpath(found, report_dir).replace(os.sep, "/") if found else None
        blocks.append(Figure(name, caption, rel, found))
    return blocks


def appendix_blocks(manifest: dict) -> list:
    blocks = [Heading(2, "Appendix")]
    _, unmatched = spec_options.classify(manifest.get("options"))
    if unmatched:
        blocks += [Heading(3, "Other options in force"),
                   Table(("option", "value"), tuple((f"`{k}`", v) for k, v in unmatched))]
    scenario = manifest.get("effective_scenario", manifest.get("scenario"))
    if isinstance(scenario, dict):
        text = json.dumps(scenario, indent=2, sort_keys=True, ensure_ascii=False)
        blocks += [Heading(3, "Effective scenario (manifest.json)"), Pre(text)]
    return blocks if len(blocks) > 1 else []


def chattering_blocks(chattering) -> list:
    """The input metrics of fig6's zoomed window (from the CSV), which claim 3 judges."""
    if not isinstance(chattering, dict) or not isinstance(chattering.get("runs"), dict):
        return []
    t0, t1 = chattering["window"]
    rows = []
    cols = {(u, stat): [] for u in outdir_io.INPUTS for stat in INPUT_STATS}
    names = list(chattering["runs"])
    for name in names:
        inputs = chattering["runs"][name]
        for (u, stat), store in cols.items():
            value = None
            if isinstance(inputs, dict):
                value = outdir_io.number_or_none((inputs.get(u) or {}).get(stat))
            store.append((value, isinstance(inputs, dict)))
    marked = {k: _best_marks(v) for k, v in cols.items()}
    for i, name in enumerate(names):
        rows.append((name,) + tuple(marked[(u, stat)][i] for u in outdir_io.INPUTS
                                    for stat in INPUT_STATS))
    header = ("controller",) + tuple(_input_header(u, stat) for u in outdir_io.INPUTS
                                     for stat in INPUT_STATS)
    return [Heading(3, f"Window {t0:g}-{t1:g} s (Fig. 6 zoom, from the CSV): inputs "
                       "(chattering)"),
            Para("Computed from the time series with the definitions of metrics.json; "
                 "– and † mark a run that does not cover the window."),
            Table(header, tuple(rows), "l" + "r" * 8)]


POSITION_AXES = ("x", "y", "z")
ATTITUDE_AXES = ("roll", "pitch", "yaw")


def _rmse_norm(w: dict, axes) -> float | None:
    """sqrt of the sum of squared per-axis RMSEs: the RMS of the error vector."""
    values = [outdir_io.number_or_none(((w.get("axes") or {}).get(a) or {}).get("rmse"))
              for a in axes]
    if any(v is None for v in values):
        return None
    return math.sqrt(sum(v * v for v in values))


def ranking_rows(metrics: dict) -> tuple:
    """(rank, controller, law, position RMS, attitude RMS, status) rows: completed runs first,
    ordered by the position error after the disturbance onset (the whole run without one),
    then by the attitude error; diverged runs last, the later divergence first."""
    runs = metrics["runs"]
    wname = "after_disturbance" if any(outdir_io.window(r, "after_disturbance")
                                       for r in runs) else "whole"
    scored, failed = [], []
    for run in runs:
        w = outdir_io.window(run, wname)
        done = w is not None and claims_mod.window_complete(run, w)
        pos = _rmse_norm(w, POSITION_AXES) if done else None
        att = _rmse_norm(w, ATTITUDE_AXES) if done else None
        if pos is not None and att is not None:
            scored.append((pos, att, run))
        else:
            div = run.get("divergence") if isinstance(run.get("divergence"), dict) else {}
            failed.append((-(outdir_io.number_or_none(div.get("time")) or 0.0), run))
    scored.sort(key=lambda e: (e[0], e[1]))
    failed.sort(key=lambda e: e[0])
    rows = [(str(i + 1), r["controller"], str(r.get("law", "?")), fmt(p), fmt(a), "completed")
            for i, (p, a, r) in enumerate(scored)]
    rows += [("–", r["controller"], str(r.get("law", "?")), "–", "–", _run_status(r))
             for _, r in failed]
    return wname, tuple(rows)


def divergence_blocks(metrics: dict) -> list:
    """One line per controller that diverged: when and why; or that every run completed."""
    failed = [r for r in metrics["runs"] if r.get("status") != "completed"]
    if not failed:
        return [Para(f"**Every controller completed the run** ({len(metrics['runs'])}).")]
    return [Para("**Diverged:** " + "; ".join(f"`{r['controller']}` ({r['law']}): "
                                                f"{_run_status(r)}" for r in failed) + ".")]


def answer_blocks(metrics: dict, claim_list: list) -> list:
    """The first screen: the verdicts, the divergences and the ranking."""
    counts = [(v, sum(c.verdict == v for c in claim_list))
              for v in (claims_mod.REPRODUCED, claims_mod.NOT_REPRODUCED,
                        claims_mod.NOT_APPLICABLE)]
    summary = ", ".join(f"**{n} {v}**" for v, n in counts if n)
    # The claim alone (its source and rule are in the rules table further down).
    rows = tuple((c.key, c.statement, f"**{c.verdict}**", c.evidence) for c in claim_list)
    wname, ranking = ranking_rows(metrics)
    return ([Heading(2, f"Verdicts on the paper's claims: {summary}")]
            + divergence_blocks(metrics)
            + [Table(("#", "claim (paper)", "verdict", "evidence"), rows),
               Para(f"**Ranking** (window {wname}: RMS of the position error vector; the "
                    "attitude error breaks ties; diverged runs last):"),
               Table(("rank", "controller", "law", "position RMS [m]", "attitude RMS [rad]",
                      "status"), ranking, "lllrrl")])


def build_blocks(metrics: dict, manifest: dict, figure_specs, figures_dir: str,
                 report_dir: str, notes=(), chattering=None, interactive=None) -> list:
    """interactive: the Interactive block (None: the Markdown's pointer alone)."""
    name = metrics.get("scenario") or manifest.get("scenario_name") or "?"
    claim_list = claims_mod.evaluate_claims(metrics, chattering)
    blocks = [Heading(1, f"quadsmc reproduction report: {name}")]
    for note in notes:
        blocks.append(Para(f"**Note:** {note}"))
    blocks.append(Section("answer", tuple(answer_blocks(metrics, claim_list))))
    blocks.append(interactive or Interactive(
        None, "The interactive time series are in report.html (open it in a browser)."))
    blocks += claims_blocks(claim_list)
    blocks += metrics_blocks(metrics)
    blocks += chattering_blocks(chattering)
    blocks += figure_blocks(figure_specs, figures_dir, report_dir)
    blocks += scenario_blocks(metrics, manifest)
    blocks += options_blocks(manifest)
    blocks.append(Para(f"Reproduction of {PAPER}, from the outputs of `quadsmc run` in this "
                       "folder (metrics.json, manifest.json and the per-controller CSV files). "
                       "Written by tools/plot/quadsmc_plot.py; the rules behind the verdicts "
                       "are in tools/plot/claims.py."))
    blocks += appendix_blocks(manifest)
    return blocks


def _write_atomic(path: str, text: str):
    tmp = f"{path}.tmp"
    try:
        with open(tmp, "w", encoding="utf-8", newline="\n") as f:
            f.write(text)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def write_report(outdir: str, metrics: dict, manifest: dict, figure_specs, notes=(),
                 chattering=None, interactive=None) -> list:
    """Writes OUTDIR/report.md and OUTDIR/report.html; returns their paths.

    figure_specs: [(name, caption)] in display order; figures are taken from OUTDIR/figures.
    chattering: fig6's zoomed-window input metrics from the CSV (claims.claim_chattering).
    interactive: the Interactive block of report.html (None: a pointer alone).
    """
    figures_dir = os.path.join(outdir, "figures")
    blocks = build_blocks(metrics, manifest, figure_specs, figures_dir, outdir, notes,
                          chattering, interactive)
    name = metrics.get("scenario") or manifest.get("scenario_name") or "?"
    return write_documents(outdir, blocks, f"quadsmc reproduction report: {name}")


def write_documents(outdir: str, blocks: list, title: str) -> list:
    """OUTDIR/report.md and OUTDIR/report.html from the same blocks; returns their paths."""
    md_path = os.path.join(outdir, "report.md")
    html_path = os.path.join(outdir, "report.html")
    _write_atomic(md_path, to_markdown(blocks))
    _write_atomic(html_path, to_html(blocks, title))
    return [md_path, html_path]
