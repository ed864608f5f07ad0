#!/usr/bin/python3
"""Draw the figures (and the reproduction report) of one quadsmc output folder.

usage: quadsmc_plot.py OUTDIR [--formats png,pdf,svg|none] [--zoom T0,T1] [--no-report] [--quiet]

Every folder gets OUTDIR/report.html (interactive, self-contained: the charting library and the
data inlined, page.py) and OUTDIR/report.md; static figures OUTDIR/figures/<figure>.<format> only
for the formats asked (default none). A `quadsmc run` folder (metrics.json): the time series
(interactive.py), figures drawn in parallel processes (figures.py). A `quadsmc sweep` or `merge`
folder (samples.csv and summary.json, no metrics.json): the completion, the paired verdicts and
the distributions (sweep_page.py; figures sweep_*, sweep_figures.py). A `quadsmc tune` folder
(tune.json): the ranking and the convergence (tune_page.py; figure tune_convergence,
tune_figures.py).

Exit codes:
  0  report (and the figures asked for) written
  1  unexpected failure (an I/O error writing the outputs, a bug)
  2  usage error, or OUTDIR's files missing or malformed (the message names file and field)
  4  numpy (or, for figures, matplotlib) cannot be imported by this interpreter: the report was
     still written, without what needs them (install python3-numpy python3-matplotlib)
"""

from __future__ import annotations

import argparse
import math
import os
import sys

sys.dont_write_bytecode = True  # leave no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

import figure_catalog  # noqa: E402
import outdir_io  # noqa: E402
import report  # noqa: E402

EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_NO_MATPLOTLIB = 0, 1, 2, 4
ALL_FORMATS = ("png", "pdf", "svg")
DEFAULT_ZOOM_LENGTH = 2.0  # [s]: fig6's zoom window, 30-32 s for the paper's scenario
DEFAULT_HF_CUTOFF_HZ = 10.0  # the metrics' default (MetricsConfig::hf_cutoff_hz)


class UsageError(Exception):
    pass


def parse_formats(text: str) -> tuple:
    """The formats of --formats in a fixed order; "none" is the empty tuple."""
    if text.strip().lower() == "none":
        return ()
    formats = tuple(f.strip().lower() for f in text.split(",") if f.strip())
    bad = [f for f in formats if f not in ALL_FORMATS]
    if not formats or bad:
        raise UsageError(f"--formats = {text!r}: expected a comma-separated subset of "
                         f"{','.join(ALL_FORMATS)}, or none")
    return tuple(f for f in ALL_FORMATS if f in formats)  # fixed order, no duplicates


def parse_zoom(text: str) -> tuple:
    parts = text.split(",")
    try:
        t0, t1 = (float(p) for p in parts)
    except ValueError:
        raise UsageError(f"--zoom = {text!r}: expected two times in seconds, T0,T1") from None
    if not (math.isfinite(t0) and math.isfinite(t1) and 0.0 <= t0 < t1):
        raise UsageError(f"--zoom = {text!r}: expected finite times with 0 <= T0 < T1")
    return t0, t1


def default_zoom(onset, duration) -> tuple:
    """[onset, onset + 2 s] (30-32 s in the paper), else 30-32 s, kept inside the run."""
    start = onset if onset is not None else 30.0
    if duration is None or start + DEFAULT_ZOOM_LENGTH <= duration:
        return start, start + DEFAULT_ZOOM_LENGTH
    length = min(DEFAULT_ZOOM_LENGTH, duration / 10.0)
    return duration - length, duration


def hf_cutoff(manifest: dict) -> float:
    """The metrics' high-frequency cutoff in force, from manifest.json options when recorded."""
    options = manifest.get("options")
    if isinstance(options, dict):
        for key in sorted(options):
            if key.endswith("hf_cutoff_hz"):
                value = outdir_io.number_or_none(options[key])
                if value is not None and value > 0.0:
                    return value
    return DEFAULT_HF_CUTOFF_HZ


def chattering_metrics(series_by_run: dict, zoom: tuple, cutoff_hz: float) -> dict:
    """Input metrics of fig6's zoomed window per run (None where a run does not cover it)."""
    import window_metrics

    return {"window": zoom,
            "runs": {name: (window_metrics.input_metrics(series, zoom[0], zoom[1], cutoff_hz)
                            if series is not None else None)
                     for name, series in series_by_run.items()}}


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="quadsmc_plot.py",
        description="Draw the figures and write report.md / report.html of a quadsmc output "
                    "folder.",
        epilog="exit codes: 0 written; 1 unexpected failure; 2 usage or input error; "
               "4 matplotlib/numpy missing (report written without figures)")
    p.add_argument("outdir", metavar="OUTDIR",
                   help="output folder of `quadsmc run`, `sweep`, `merge` or `tune`")
    p.add_argument("--formats", default=None,
                   help="static figures: a comma-separated subset of png,pdf,svg, or none "
                        "(default: none; report.html is interactive)")
    p.add_argument("--zoom", default=None, metavar="T0,T1",
                   help="fig6 zoom window [s] (default: the disturbance onset + 2 s, 30,32 for "
                        "the paper)")
    p.add_argument("--no-report", action="store_true", help="figures only")
    p.add_argument("--quiet", action="store_true", help="print nothing on success")
    p.add_argument("--no-summary", action="store_true",
                   help="no closing lines on stdout (the CLI prints its own); progress stays")
    p.add_argument("--series-cache", default=None, metavar="DIR",
                   help="folder of <controller>.npy copies of the CSV files (the CLI writes "
                        "them: binary reads much faster than text)")
    return p


def missing_plotting_library(error: ImportError) -> str:
    return (f"figures skipped: {sys.executable} cannot import {error.name or 'matplotlib'}; "
            "install python3-matplotlib (Debian) or run tools/plot/quadsmc_plot.py with an "
            "interpreter that has matplotlib and numpy")


def _folder_page(args, outdir: str, kind: str, load, draw_figures, write_page) -> int:
    """A sweep or tune folder: report.md and the interactive report.html (write_page(outdir,
    data, warn)) unless --no-report, and the static figures (draw_figures(data, directory,
    formats) -> paths, which imports matplotlib) only for the formats asked. load(outdir) checks
    the folder first: malformed input is exit 2 before anything is written."""
    formats = parse_formats(args.formats) if args.formats is not None else ()
    if args.zoom is not None:
        raise UsageError(f"--zoom = {args.zoom!r}: applies to the time series of a `quadsmc run` "
                         f"folder; {outdir} is a {kind} folder")
    try:
        import numpy  # noqa: F401  (the histograms, the running minima)
    except ImportError as e:
        print(f"quadsmc_plot: {missing_plotting_library(e)}", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB
    data = load(outdir)
    code = EXIT_OK
    written = []
    directory = os.path.join(outdir, "figures")
    if formats:
        try:
            written = draw_figures(data, directory, formats)
        except ImportError as e:
            print(f"quadsmc_plot: {missing_plotting_library(e)}", file=sys.stderr)
            code = EXIT_NO_MATPLOTLIB
    if not args.no_report:
        write_page(outdir, data, warn)
    if not args.quiet and not args.no_summary:
        if written:
            print(f"figures: {directory} ({len(written) // len(formats)} {kind} figures x "
                  f"{len(formats)} formats: {','.join(formats)})")
        if not args.no_report:
            print(f"report:  {os.path.join(outdir, 'report.html')} and report.md")
    return code


def run_sweep(args, outdir: str) -> int:
    """A sweep folder's page (sweep_page.py) and, when asked, figures (sweep_figures.py)."""
    import sweep_page

    outdir_io.load_sweep_summary(outdir)  # malformed input is exit 2 even without numpy

    def load(folder):
        import sweep_data
        return sweep_data.load(folder)

    def draw(data, directory, formats):
        import sweep_figures  # imports matplotlib
        return sweep_figures.write_sweep_figures(data, directory, formats)

    return _folder_page(args, outdir, "sweep", load, draw, sweep_page.write)


class Progress:
    """One line per stage on stderr while a slow stage runs; silent with --quiet."""

    def __init__(self, quiet: bool):
        self.quiet = quiet

    def __call__(self, text: str):
        if not self.quiet:
            print(f"quadsmc_plot: {text}", file=sys.stderr, flush=True)


def load_runs(outdir: str, metrics: dict, cache_dir):
    """[{name, law, status, diverged, divergence_time, color, dash, series, record}] and the
    notes on missing CSV files; series None where the CSV is absent."""
    from plot_style import assign_styles

    styles = assign_styles([(r["controller"], r["law"]) for r in metrics["runs"]])
    runs, notes = [], []
    for r in metrics["runs"]:
        path = outdir_io.csv_path(outdir, r["controller"])
        series = None
        if os.path.exists(path):
            series = outdir_io.load_series(path, cache_dir)
        else:
            notes.append(f"{os.path.basename(path)} not found: {r['controller']} is missing "
                         "from the time-series figures")
        div = r.get("divergence")
        t_div = outdir_io.number_or_none(div.get("time")) if isinstance(div, dict) else None
        if t_div is None and r["status"] != "completed":
            t_div = outdir_io.number_or_none(r.get("end_time"))
        style = styles[r["controller"]]
        runs.append({"name": r["controller"], "law": r["law"], "status": r["status"],
                     "diverged": r["status"] != "completed", "divergence_time": t_div,
                     "style": style, "color": style.color, "dash": list(style.dashes),
                     "series": series, "record": r})
    return runs, notes


def warn(text: str):
    print(f"quadsmc_plot: warning: {text}", file=sys.stderr)


def interactive_block(runs: list, onset, zoom, duration):
    """The report's interactive section, or a pointer saying why it is missing."""
    import interactive
    import page

    return page.interactive_block(
        "interactive", "Time series (interactive)",
        '<div id="controls"></div><div id="trajectory-view"></div><div id="charts"></div>',
        interactive.payload(runs, onset, zoom, duration), "report.js",
        "The interactive time series are in report.html (open it in a browser).", warn)


def run_tune(args, outdir: str) -> int:
    """A tune folder's page (tune_page.py) and, when asked, the convergence figure."""
    import tune_page

    def load(folder):
        import tune_data
        try:
            return tune_data.load(folder)
        except tune_data.TuneFolderError as e:
            raise UsageError(str(e)) from e

    def draw(data, directory, formats):
        import tune_figures  # imports matplotlib
        return tune_figures.write_tune_figures(data, directory, formats)

    return _folder_page(args, outdir, "tune", load, draw, tune_page.write)


def run(argv) -> int:
    args = build_parser().parse_args(argv)  # exits with 2 on a usage error
    outdir = args.outdir
    if not os.path.isdir(outdir):
        raise UsageError(f"OUTDIR = {outdir!r}: not a directory")
    if outdir_io.is_sweep_folder(outdir):
        return run_sweep(args, outdir)
    if os.path.isfile(os.path.join(outdir, "tune.json")):
        return run_tune(args, outdir)
    # A run folder's default is report.html alone: matplotlib is imported only for figures.
    formats = parse_formats(args.formats) if args.formats is not None else ()
    progress = Progress(args.quiet)
    metrics = outdir_io.load_metrics(outdir)
    manifest = outdir_io.load_manifest(outdir)
    duration = outdir_io.number_or_none(metrics.get("duration"))
    onset = outdir_io.disturbance_onset(metrics)
    if args.zoom is not None:
        zoom = parse_zoom(args.zoom)
        if duration is not None and zoom[0] >= duration:
            raise UsageError(f"--zoom = {args.zoom!r}: starts at or after the run's end "
                             f"({duration:g} s)")
    else:
        zoom = default_zoom(onset, duration)
    figure_specs = [(e.name, e.caption) for e in figure_catalog.CATALOG]

    try:
        import numpy  # noqa: F401  (the time series, the decimation, the window metrics)
    except ImportError as e:
        note = missing_plotting_library(e)
        if not args.no_report:
            report.write_report(outdir, metrics, manifest, figure_specs, notes=[note])
        print(f"quadsmc_plot: {note}", file=sys.stderr)
        return EXIT_NO_MATPLOTLIB

    runs, notes = load_runs(outdir, metrics, args.series_cache)
    for note in notes:
        print(f"quadsmc_plot: warning: {note}", file=sys.stderr)
    written = []
    code = EXIT_OK
    if formats:
        try:
            import figures  # imports matplotlib
        except ImportError as e:
            note = missing_plotting_library(e)
            print(f"quadsmc_plot: {note}", file=sys.stderr)
            notes.append(note)
            code = EXIT_NO_MATPLOTLIB
        else:
            plot = figures.Plot(
                [figures.RunData(r["name"], r["law"], r["status"], r["divergence_time"],
                                 r["style"], r["series"], r["record"]) for r in runs],
                onset, zoom, hf_cutoff(manifest), duration,
                {r["controller"]: {w["name"]: w for w in r.get("windows", []) or []
                                   if isinstance(w, dict) and isinstance(w.get("name"), str)}
                 for r in metrics["runs"]})
            directory = os.path.join(outdir, "figures")
            written += figures.write_figures(plot, directory, formats, progress=progress)
    if not args.no_report:
        cutoff = hf_cutoff(manifest)
        chattering = chattering_metrics({r["name"]: r["series"] for r in runs}, zoom, cutoff)
        written += report.write_report(outdir, metrics, manifest, figure_specs, notes=notes,
                                       chattering=chattering,
                                       interactive=interactive_block(runs, onset, zoom,
                                                                     duration))
    if not args.quiet and not args.no_summary:
        if formats and code == EXIT_OK:
            n = len(figure_catalog.CATALOG)
            print(f"figures: {os.path.join(outdir, 'figures')} ({n} figures x {len(formats)} "
                  f"formats: {','.join(formats)})")
        if not args.no_report:
            print(f"report:  {os.path.join(outdir, 'report.html')} and report.md")
    return code


def main(argv=None) -> int:
    try:
        return run(sys.argv[1:] if argv is None else argv)
    except (UsageError, outdir_io.InputError) as e:
        print(f"quadsmc_plot: error: {e}", file=sys.stderr)
        return EXIT_USAGE
    except OSError as e:
        print(f"quadsmc_plot: error: {e}", file=sys.stderr)
        return EXIT_FAILURE


if __name__ == "__main__":
    status = main()
    # Every file is written and closed: leave without the interpreter's teardown, which frees the
    # time series and each matplotlib object one by one (a fifth of a second after figures).
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(status)
