"""Reading a quadsmc output folder: metrics.json, manifest.json and one CSV per controller of a
`quadsmc run`; samples.csv and summary.json of a `quadsmc sweep` (or merge, or shard) folder.

The JSON readers use only the standard library, so the report (and the claims) can be written
by an interpreter without numpy; load_series and load_samples need numpy.
"""

from __future__ import annotations

import csv
import json
import math
import os
import re
import warnings
from dataclasses import dataclass


class InputError(Exception):
    """A missing or malformed file of the output folder (exit code 2)."""


AXES = ("x", "y", "z", "roll", "pitch", "yaw")
INPUTS = ("u1", "u2", "u3", "u4")


def _expand(prefix: str, count: int, sep: str = "") -> list:
    return [f"{prefix}{sep}{i}" for i in range(1, count + 1)]


# The columns every controller's CSV has (docs/outputs.md); each controller kind adds its own
# between the inputs and the disturbance (the sliding-mode kind: SMC_COLUMNS).
CSV_COLUMNS = (
    ["t", "x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r"]
    + ["x_ref", "y_ref", "z_ref", "vx_ref", "vy_ref", "vz_ref", "phi_des", "theta_des", "psi_des"]
    + ["e_x", "e_y", "e_z", "e_phi", "e_theta", "e_psi"]
    + ["u1", "u2", "u3", "u4", "w1", "w2", "w3", "w4"]
    + ["d_x", "d_y", "d_z", "d_phi", "d_theta", "d_psi"]
)
SMC_COLUMNS = _expand("s", 6) + _expand("int", 6) + _expand("mu1", 6, "_") + _expand("mu2", 6, "_")


def read_json(path: str, required: bool, producer: str = "quadsmc run") -> dict | None:
    """Parses a JSON object; None when the file is absent and not required."""
    if not os.path.exists(path):
        if required:
            raise InputError(f"{path}: file not found (expected the output of `{producer}`)")
        return None
    try:
        with open(path, encoding="utf-8") as f:
            value = json.load(f)
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read: {e}") from e
    except json.JSONDecodeError as e:
        raise InputError(
            f"{path}: invalid JSON at line {e.lineno} column {e.colno}: {e.msg}") from e
    if not isinstance(value, dict):
        raise InputError(f"{path}: top-level value is a {type(value).__name__}, expected an object")
    return value


def number_or_none(value):
    """A finite float, or None for null, missing, non-numeric or non-finite values."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def load_metrics(outdir: str) -> dict:
    """metrics.json, checked for the fields the figures and the report rely on."""
    path = os.path.join(outdir, "metrics.json")
    metrics = read_json(path, required=True)
    runs = metrics.get("runs")
    if not isinstance(runs, list) or not runs:
        raise InputError(f"{path}: 'runs' = {json.dumps(runs)}, expected a non-empty list")
    seen = set()
    for i, run in enumerate(runs):
        where = f"{path}: runs[{i}]"
        if not isinstance(run, dict):
            raise InputError(f"{where} is a {type(run).__name__}, expected an object")
        name = run.get("controller")
        if not isinstance(name, str) or not name:
            raise InputError(
                f"{where}.controller = {json.dumps(name)}, expected a non-empty string")
        if name in seen:
            raise InputError(f"{where}.controller = {json.dumps(name)} appears twice")
        seen.add(name)
        if not isinstance(run.get("law"), str):
            raise InputError(f"{where}.law = {json.dumps(run.get('law'))}, expected a string")
        status = run.get("status")
        if status not in ("completed", "diverged"):
            raise InputError(
                f"{where}.status = {json.dumps(status)}, expected \"completed\" or \"diverged\"")
        windows = run.get("windows", [])
        if not isinstance(windows, list):
            raise InputError(f"{where}.windows = {json.dumps(windows)}, expected a list")
    for key in ("duration", "step"):
        if key in metrics and number_or_none(metrics[key]) is None:
            raise InputError(f"{path}: '{key}' = {json.dumps(metrics[key])}, expected a number")
    return metrics


def load_manifest(outdir: str) -> dict:
    """manifest.json, or an empty object when absent (it only feeds the report's summary)."""
    return read_json(os.path.join(outdir, "manifest.json"), required=False) or {}


def csv_path(outdir: str, controller: str) -> str:
    return os.path.join(outdir, f"{controller}.csv")


def load_series(path: str, cache_dir: str | None = None):
    """One controller's CSV as {column name: 1-D float array}; numpy is imported here only.

    Every column of CSV_COLUMNS must be present (a controller's own columns are kept). A CSV with a header
    and no rows (a run that diverged at once) gives empty arrays. Non-finite values are kept
    as they are; plotting masks them. cache_dir: a folder with <stem>.npy, the same numbers in
    binary (written by the CLI, app/plot_step.cpp), read instead of parsing the text when it
    has the header's column count.
    """
    import numpy as np

    cached = None
    if cache_dir is not None:
        npy = os.path.join(cache_dir, os.path.splitext(os.path.basename(path))[0] + ".npy")
        if os.path.exists(npy):
            cached = npy
    try:
        with open(path, encoding="ascii", newline="") as f:
            header = next(csv.reader([f.readline()]), [])
            header = [h.strip() for h in header]
            if not header or header == [""]:
                raise InputError(f"{path}: empty file, expected a header row")
            missing = [c for c in CSV_COLUMNS if c not in header]
            if missing:
                raise InputError(
                    f"{path}: missing column(s) {', '.join(missing)}; expected the columns of "
                    "docs/outputs.md")
            try:
                data = np.load(cached) if cached is not None else None
                if data is None or data.ndim != 2 or data.shape[1] != len(header):
                    with warnings.catch_warnings():
                        warnings.simplefilter("ignore", UserWarning)  # "no data": header only
                        data = np.loadtxt(f, delimiter=",", dtype=np.float64, ndmin=2)
            except ValueError as e:
                raise InputError(f"{path}: malformed numeric data: {e}") from e
    except FileNotFoundError as e:
        raise InputError(f"{path}: file not found") from e
    except (OSError, UnicodeDecodeError) as e:
        raise InputError(f"{path}: cannot read: {e}") from e
    if data.size == 0:
        data = np.zeros((0, len(header)))
    if data.shape[1] != len(header):
        raise InputError(
            f"{path}: {data.shape[1]} values per row, header has {len(header)} columns")
    return {name: np.ascontiguousarray(data[:, j]) for j, name in enumerate(header)}


def window(run: dict, name: str) -> dict | None:
    """The metrics window called `name` of one run, or None."""
    for w in run.get("windows", []) or []:
        if isinstance(w, dict) and w.get("name") == name:
            return w
    return None


def disturbance_onset(metrics: dict) -> float | None:
    return number_or_none(metrics.get("disturbance_onset"))


# ---------------------------------------------------------------------------------------------
# Sweep folders (docs/sweeps.md, "Outputs")

SAMPLES_CSV, SUMMARY_JSON = "samples.csv", "summary.json"
REASONS = ("non_finite_state", "attitude_limit", "position_limit")
# The numbers samples.csv holds: shortest round-trip text, or nan / inf (never "1_0", " 1").
_NUMBER = re.compile(r"-?(inf|nan|(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)")


def is_sweep_folder(outdir: str) -> bool:
    """A folder of `quadsmc sweep` / `merge`: samples.csv or summary.json, and no metrics.json."""
    def has(name):
        return os.path.exists(os.path.join(outdir, name))

    return not has("metrics.json") and (has(SAMPLES_CSV) or has(SUMMARY_JSON))


def _need(obj: dict, key: str, kinds, where: str, what: str):
    value = obj.get(key) if isinstance(obj, dict) else None
    if not isinstance(value, kinds) or isinstance(value, bool):
        raise InputError(f"{where}.{key} = {json.dumps(value)}, expected {what}")
    return value


def _count(obj: dict, key: str, where: str) -> int:
    value = _need(obj, key, int, where, "a count (an integer >= 0)")
    if value < 0:
        raise InputError(f"{where}.{key} = {value}, expected a count (an integer >= 0)")
    return value


def load_sweep_summary(outdir: str) -> dict:
    """summary.json, checked for the fields the sweep figures rely on."""
    path = os.path.join(outdir, SUMMARY_JSON)
    summary = read_json(path, required=True, producer="quadsmc sweep")
    if _count(summary, "samples", path) == 0:
        raise InputError(f"{path}: 'samples' = 0, expected at least one sample")
    compare = _need(summary, "compare", list, path, "a list of metric names")
    if not all(isinstance(m, str) and m for m in compare):
        raise InputError(f"{path}.compare = {json.dumps(compare)}, expected metric names")
    controllers = _need(summary, "controllers", list, path, "a non-empty list")
    if not controllers:
        raise InputError(f"{path}.controllers = [], expected a non-empty list")
    seen = set()
    for i, c in enumerate(controllers):
        where = f"{path}: controllers[{i}]"
        name = _need(c, "name", str, where, "a controller name")
        if name in seen or not name:
            raise InputError(f"{where}.name = {json.dumps(name)} appears twice or is empty")
        seen.add(name)
        for key in ("samples", "completed"):
            _count(c, key, where)
        ci = _need(c, "completion_rate_ci95", list, where, "[low, high]")
        if len(ci) != 2 or any(number_or_none(v) is None for v in ci):
            raise InputError(f"{where}.completion_rate_ci95 = {json.dumps(ci)}, expected [low, "
                             "high]")
        divergences = _need(c, "divergences", dict, where, "an object of counts")
        for reason in REASONS:
            _count(divergences, reason, f"{where}.divergences")
        _need(c, "metrics", dict, where, "an object")
    for i, p in enumerate(_need(summary, "paired", list, path, "a list")):
        where = f"{path}: paired[{i}]"
        for key in ("a", "b", "metric"):
            _need(p, key, str, where, "a name")
        for key in ("a_wins", "b_wins", "ties"):
            _count(p, key, where)
    return summary


def _samples_rows(path: str, header_only: bool) -> list:
    try:
        with open(path, encoding="ascii", newline="") as f:
            reader = csv.reader(f)
            rows = [next(reader, [])] if header_only else list(reader)
    except FileNotFoundError as e:
        raise InputError(f"{path}: file not found (expected the output of `quadsmc sweep`)") \
            from e
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise InputError(f"{path}: cannot read: {e}") from e
    if not rows or not rows[0]:
        raise InputError(f"{path}: empty file, expected a header row")
    return rows


def samples_header(outdir: str) -> list:
    """The column names of samples.csv."""
    return _samples_rows(os.path.join(outdir, SAMPLES_CSV), header_only=True)[0]


@dataclass
class SweepSamples:
    """The columns of samples.csv the figures use (numpy arrays, one entry per row)."""

    path: str
    sample: object  # int64 sample indices
    status: dict  # controller -> bool array, True where the run completed
    reason: dict  # controller -> list of divergence reasons ("none" for a completed run)
    values: dict  # (controller, metric) -> float64 array; nan where diverged or not existing
    end_time: dict = None  # controller -> float64 array [s]: the divergence time of a diverged run


def load_samples(outdir: str, controllers: list, metrics: list) -> SweepSamples:
    """samples.csv: sample index, status, reason and the given metrics of each controller.

    A diverged run's metric cell must be empty, a completed run's a number (`nan` when the
    value does not exist); anything else is an InputError naming the line and the column.
    """
    import numpy as np

    path = os.path.join(outdir, SAMPLES_CSV)
    rows = _samples_rows(path, header_only=False)
    header = rows[0]
    column = {name: j for j, name in enumerate(header)}
    wanted = ["sample"] + [f"{c}.{f}" for c in controllers
                           for f in ("status", "reason", "end_time")] + \
        [f"{c}.{m}" for c in controllers for m in metrics]
    missing = [name for name in wanted if name not in column]
    if missing:
        raise InputError(f"{path}: missing column(s) {', '.join(missing)}; expected the columns "
                         "of docs/sweeps.md (samples.csv) for the controllers of summary.json")
    body = rows[1:]
    for line, row in enumerate(body, start=2):
        if len(row) != len(header):
            raise InputError(f"{path}: line {line}: {len(row)} values, header has "
                             f"{len(header)} columns")

    def cell(line, row, name):
        return row[column[name]]

    sample = []
    for line, row in enumerate(body, start=2):
        text = cell(line, row, "sample")
        if not text.isdigit():
            raise InputError(f"{path}: line {line}, column sample = {text!r}, expected a sample "
                             "index (an integer >= 0)")
        sample.append(int(text))
    status, reason, values, end_time = {}, {}, {}, {}
    for c in controllers:
        done = []
        for line, row in enumerate(body, start=2):
            text = cell(line, row, f"{c}.status")
            if text not in ("completed", "diverged"):
                raise InputError(f"{path}: line {line}, column {c}.status = {text!r}, expected "
                                 "completed or diverged")
            done.append(text == "completed")
            why = cell(line, row, f"{c}.reason")
            if why not in (("none",) if done[-1] else REASONS):
                allowed = "none" if done[-1] else " or ".join(REASONS)
                raise InputError(f"{path}: line {line}, column {c}.reason = {why!r}, expected "
                                 f"{allowed} for a {text} run")
        status[c] = np.array(done, dtype=bool)
        reason[c] = [cell(line, row, f"{c}.reason") for line, row in enumerate(body, start=2)]
        ends = []
        for line, row in enumerate(body, start=2):
            text = cell(line, row, f"{c}.end_time")
            if _NUMBER.fullmatch(text) is None:
                raise InputError(f"{path}: line {line}, column {c}.end_time = {text!r}, expected "
                                 "the end of the flight in seconds")
            ends.append(float(text))
        end_time[c] = np.array(ends)
        for m in metrics:
            name = f"{c}.{m}"
            out = np.full(len(body), np.nan)
            for k, (line, row) in enumerate(enumerate(body, start=2)):
                text = cell(line, row, name)
                if not done[k]:
                    if text != "":
                        raise InputError(f"{path}: line {line}, column {name} = {text!r}, "
                                         "expected an empty cell (the run diverged)")
                    continue
                if _NUMBER.fullmatch(text) is None:
                    raise InputError(f"{path}: line {line}, column {name} = {text!r}, expected "
                                     "a number (nan when the value does not exist)")
                out[k] = float(text)
            values[(c, m)] = out
    return SweepSamples(path, np.array(sample, dtype=np.int64), status, reason, values, end_time)
