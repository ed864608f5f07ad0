#!/usr/bin/env python3
"""The realism ladder (docs/realism.md): fly every rung of a rungs file, write one table.

Each rung is the base scenario with its `--set` assignments; `quadsmc run` writes the rung's
outputs to OUT/<rung>/ and this script collects, per rung and controller, completion, RMSE of
position and attitude after the disturbance onset, the largest rotor-saturation fraction and the
chattering (high-frequency power share of the torque inputs u2..u4) into OUT/ladder.md and
OUT/ladder.csv.

    python3 tools/realism/ladder.py [--quadsmc build/release/app/quadsmc]
        [--rungs scenarios/realism-ladder/rungs.toml] [--out out/realism-ladder] [--jobs N]
"""
import argparse
import csv
import json
import math
import os
import shutil
import subprocess
import sys
import tomllib
from concurrent.futures import ThreadPoolExecutor

WINDOW = "after_disturbance"


def fail(message):
    print(f"realism-ladder: error: {message}", file=sys.stderr)
    sys.exit(2)


def load_rungs(path):
    try:
        with open(path, "rb") as f:
            spec = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        fail(f"{path}: {e}")
    base = spec.get("base")
    rungs = spec.get("rung")
    if not isinstance(base, str):
        fail(f"{path}: base = {base!r}: must be the path of the base scenario (a string)")
    if not isinstance(rungs, list) or not rungs:
        fail(f"{path}: rung: must be one or more [[rung]] tables")
    names = set()
    for i, r in enumerate(rungs):
        where = f"{path}: rung[{i}]"
        if not isinstance(r.get("name"), str) or not r["name"].replace("-", "").isalnum():
            fail(f"{where}.name = {r.get('name')!r}: must be a name of letters, digits and '-'")
        if r["name"] in names:
            fail(f"{where}.name = {r['name']!r}: must be unique (it names the rung's folder)")
        names.add(r["name"])
        if not isinstance(r.get("set"), list) or not all(isinstance(s, str) for s in r["set"]):
            fail(f"{where}.set: must be a list of `--set` assignments (strings)")
        r.setdefault("what", "")
    return os.path.normpath(os.path.join(os.path.dirname(path), base)), rungs


def fly(quadsmc, base, rung, out):
    folder = os.path.join(out, rung["name"])
    cmd = [quadsmc, "run", base, "--out", folder, "--no-plot"]
    for s in rung["set"]:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    # 3: a flight diverged, every output written (a result, not a failure).
    if p.returncode not in (0, 3):
        fail(f"rung {rung['name']}: `{' '.join(cmd)}` exited {p.returncode}:\n{p.stderr.strip()}")
    with open(os.path.join(folder, "metrics.json")) as f:
        return json.load(f)


def norm(values):
    if any(v is None for v in values):
        return None
    return math.sqrt(sum(v * v for v in values))


def rows_of(rung, metrics):
    rows = []
    for run in metrics["runs"]:
        window = next((w for w in run["windows"] if w["name"] == WINDOW), None)
        completed = run["status"] == "completed"
        row = {"rung": rung["name"], "controller": run["controller"], "law": run.get("law", ""),
               "status": run["status"] if completed else f"diverged at {run['end_time']:.2f} s"}
        if completed and window is not None:
            axes, inputs = window["axes"], window["inputs"]
            row["position_rmse"] = norm([axes[a]["rmse"] for a in ("x", "y", "z")])
            row["attitude_rmse"] = norm([axes[a]["rmse"] for a in ("roll", "pitch", "yaw")])
            shares = [inputs[u]["hf_power_share"] for u in ("u2", "u3", "u4")]
            row["chattering"] = None if None in shares else sum(shares) / 3
        sat = run.get("rotor_saturation")
        row["saturation"] = max(sat.values()) if sat else None
        rows.append(row)
    return rows


def cell(v, fmt):
    return "—" if v is None else format(v, fmt)


def write_table(out, rungs, rows):
    fields = ["rung", "controller", "law", "status", "position_rmse", "attitude_rmse",
              "saturation", "chattering"]
    with open(os.path.join(out, "ladder.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})
    lines = ["# The realism ladder", "",
             f"Window `{WINDOW}` (from the disturbance onset to the end). Position and attitude: "
             "RMSE of the error vector (m, rad). Saturation: the largest fraction of time any "
             "rotor's command was clipped. Chattering: mean high-frequency power share of "
             "u2..u4. — where the flight diverged or the plant has no rotor limits.", ""]
    for rung in rungs:
        lines += [f"## {rung['name']}: {rung['what']}", "",
                  "| controller | status | position RMSE [m] | attitude RMSE [rad] "
                  "| saturation | chattering |",
                  "|---|---|---|---|---|---|"]
        for r in (r for r in rows if r["rung"] == rung["name"]):
            lines.append(f"| {r['controller']} | {r['status']} | "
                         f"{cell(r.get('position_rmse'), '.4g')} | "
                         f"{cell(r.get('attitude_rmse'), '.4g')} | "
                         f"{cell(r.get('saturation'), '.3f')} | {cell(r.get('chattering'), '.3g')} |")
        lines.append("")
    with open(os.path.join(out, "ladder.md"), "w") as f:
        f.write("\n".join(lines))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quadsmc", default="build/release/app/quadsmc")
    ap.add_argument("--rungs", default="scenarios/realism-ladder/rungs.toml")
    ap.add_argument("--out", default="out/realism-ladder")
    ap.add_argument("--jobs", type=int, default=2, help="rungs flown at once (default 2)")
    a = ap.parse_args()
    if not (os.path.isfile(a.quadsmc) and os.access(a.quadsmc, os.X_OK)):
        fail(f"--quadsmc {a.quadsmc}: not an executable (build it: cmake --build --preset release)")
    if a.jobs < 1:
        fail(f"--jobs {a.jobs}: must be >= 1")
    base, rungs = load_rungs(a.rungs)
    # The table stands for one set of runs: a stale rung folder from an earlier ladder goes, but
    # only from a ladder's own folder (one with a ladder.csv), never from anything else.
    if os.path.lexists(a.out):
        if not os.path.isdir(a.out) or (os.listdir(a.out) and
                                        not os.path.isfile(os.path.join(a.out, "ladder.csv"))):
            fail(f"--out {a.out}: exists and is not a ladder's folder (no ladder.csv): "
                 "give another folder or remove it")
        shutil.rmtree(a.out)
    os.makedirs(a.out)
    with ThreadPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(lambda r: fly(a.quadsmc, base, r, a.out), rungs))
    rows = [row for rung, m in zip(rungs, results) for row in rows_of(rung, m)]
    write_table(a.out, rungs, rows)
    print(f"realism-ladder: {len(rungs)} rungs, {len(rows)} flights: {a.out}/ladder.md")


if __name__ == "__main__":
    main()
