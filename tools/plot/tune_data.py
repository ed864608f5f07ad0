"""A quadsmc tune folder (tune.json + <controller>/history.csv) loaded (standard library and
numpy, no matplotlib): what the convergence figure (tune_figures.py) and the tune page
(tune_page.py) draw from. docs/tuning.md, "Outputs", describes the files.
"""

from __future__ import annotations

import csv
import json
import os
from dataclasses import dataclass, field

import numpy as np


class TuneFolderError(Exception):
    """A tune folder whose files are missing or malformed (the message names file and field)."""


@dataclass
class ControllerHistory:
    name: str
    evaluation: np.ndarray
    cost: np.ndarray
    failed: np.ndarray  # diverged, rejected or invalid
    status: list = field(default_factory=list)  # per evaluation: flown, diverged, rejected, invalid
    reason: list = field(default_factory=list)  # per evaluation: why a flight diverged ("" if not)


@dataclass
class TuneData:
    penalty: float
    budget: int
    algorithm: str
    controllers: list  # ControllerHistory, in tune.json order
    summary: dict = field(default_factory=dict)  # tune.json itself


def load(outdir: str) -> TuneData:
    path = os.path.join(outdir, "tune.json")
    try:
        with open(path, encoding="utf-8") as f:
            j = json.load(f)
        penalty, budget, algorithm = float(j["penalty"]), int(j["budget"]), str(j["algorithm"])
        names = [str(c["name"]) for c in j["controllers"]]
    except (OSError, ValueError, KeyError, TypeError) as e:
        raise TuneFolderError(f"{path}: not a quadsmc tune.json ({e})") from e
    controllers = []
    for name in names:
        hpath = os.path.join(outdir, name, "history.csv")
        try:
            with open(hpath, newline="", encoding="utf-8") as f:
                rows = list(csv.DictReader(f))
            evaluation = np.array([int(r["evaluation"]) for r in rows], dtype=float)
            cost = np.array([float(r["cost"]) for r in rows])
            status = [r["status"] for r in rows]
            reason = [r.get("reason") or "" for r in rows]
        except (OSError, ValueError, KeyError, TypeError) as e:
            raise TuneFolderError(f"{hpath}: not a quadsmc history.csv ({e})") from e
        failed = np.array([s != "flown" for s in status], dtype=bool)
        controllers.append(ControllerHistory(name, evaluation, cost, failed, status, reason))
    return TuneData(penalty, budget, algorithm, controllers, j)
