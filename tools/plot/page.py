"""What every interactive report.html shares (standard library): the charting library (uPlot,
installed by `npm ci` in tools/report), the shared page script (tools/report/page.js) and one
page's own script, inlined with the page's data into one section; report.py's blocks around it.

A run folder's page draws its time series (interactive.py, report.js), a sweep folder's its
distributions (sweep_page.py, sweep.js), a tune folder's its convergence (tune_page.py, tune.js).
Every page is self-contained: nothing is loaded from elsewhere, so it opens offline, and nothing
depends on the time of day, so the same folder gives the same bytes.
"""

from __future__ import annotations

import json
import os

import report

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT_DIR = os.path.normpath(os.path.join(HERE, "..", "report"))
UPLOT_JS = os.path.join(REPORT_DIR, "node_modules", "uplot", "dist", "uPlot.iife.min.js")
UPLOT_CSS = os.path.join(REPORT_DIR, "node_modules", "uplot", "dist", "uPlot.min.css")
PAGE_CSS = os.path.join(REPORT_DIR, "report.css")
COMMON_JS = os.path.join(REPORT_DIR, "page.js")


class MissingLibrary(Exception):
    """The charting library is not installed (tools/report/node_modules)."""


def _read(path: str) -> str:
    with open(path, encoding="utf-8") as f:
        return f.read()


def library_installed() -> bool:
    return os.path.exists(UPLOT_JS) and os.path.exists(UPLOT_CSS)


def section_html(section_id: str, heading: str, body_html: str, data: dict, script: str) -> str:
    """One interactive section: its heading and containers (body_html), the data as JSON in
    <script id="report-data">, the library, page.js and the page's script (a file name in
    tools/report), all inline.

    `</` never occurs inside the inlined scripts' text (it would end the <script> element):
    the JSON is written with it escaped."""
    if not library_installed():
        raise MissingLibrary(
            f"{UPLOT_JS} not found: install the charting library with `npm ci --prefix "
            f"{REPORT_DIR}` (scripts/install-deps.sh does it)")
    text = json.dumps(data, separators=(",", ":"), ensure_ascii=True, allow_nan=False)
    text = text.replace("</", "<\\/")
    return "\n".join([
        f"<style>{_read(UPLOT_CSS)}\n{_read(PAGE_CSS)}</style>",
        f'<section id="{section_id}"><h2>{heading}</h2>',
        body_html,
        "</section>",
        f'<script id="report-data" type="application/json">{text}</script>',
        f"<script>{_read(UPLOT_JS)}</script>",
        f"<script>{_read(COMMON_JS)}</script>",
        f"<script>{_read(os.path.join(REPORT_DIR, script))}</script>",
    ])


def interactive_block(section_id: str, heading: str, body_html: str, data: dict, script: str,
                      pointer: str, warn) -> report.Interactive:
    """The Interactive block of a page (report.py), or, without the library, a note saying why
    it is missing (warn(text) is told too). pointer: what report.md says in its place."""
    try:
        return report.Interactive(section_html(section_id, heading, body_html, data, script),
                                  pointer)
    except MissingLibrary as e:
        warn(f"report.html has no interactive plots: {e}")
        return report.Interactive(None, f"The interactive plots are missing: {e}.")
