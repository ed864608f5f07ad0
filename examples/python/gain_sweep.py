"""Sweeps one gain of ASOSMC and plots a metric against it, flights on a thread pool.

    PYTHONPATH=build/release/python python3 examples/python/gain_sweep.py [--out DIR]

Each value is the paper scenario with one `--set`-style override (controllers.asosmc.beta.x and
.y, the reaching gain beta of the horizontal channels, Table 2: 0.05); quadsmc.run releases the
GIL, so the threads fly in parallel. Writes DIR/gain_sweep.png (default out/python/).
"""

from __future__ import annotations

import argparse
import concurrent.futures
import os
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import quadsmc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def after_disturbance_rmse(scenario: quadsmc.Scenario, beta: float) -> tuple[float, float]:
    s = scenario.copy().update({"controllers.asosmc.beta.x": beta,
                                "controllers.asosmc.beta.y": beta})
    (r,) = quadsmc.run(s, ["asosmc"])
    if not r.completed:
        return (float("nan"), float("nan"))
    window = next(w for w in r.metrics["windows"] if w["name"] == "after_disturbance")
    return (window["axes"]["x"]["rmse"], window["inputs"]["u2"]["hf_power_share"])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out/python")
    parser.add_argument("--points", type=int, default=16)
    args = parser.parse_args()

    paper = quadsmc.Scenario.load(str(ROOT / "scenarios" / "paper.toml"))
    betas = np.geomspace(0.005, 5.0, args.points)
    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count()) as pool:
        values = list(pool.map(lambda b: after_disturbance_rmse(paper, float(b)), betas))
    rmse, chatter = (np.array(v) for v in zip(*values))
    for b, e, c in zip(betas, rmse, chatter):
        print(f"beta_xy = {b:8.4g}: after-disturbance RMSE x = {e:.4g} m, HF share u2 = {c:.3g}")

    fig, ax = plt.subplots(figsize=(7, 4), constrained_layout=True)
    ax.loglog(betas, rmse, "o-", label="RMSE x after the disturbance [m]")
    ax.loglog(betas, chatter, "s--", label="high-frequency power share of u2")
    ax.axvline(0.05, color="k", lw=0.8, ls=":", label="Table 2 (0.05)")
    ax.set_xlabel("ASOSMC beta on x and y")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "gain_sweep.png", dpi=120)
    print(f"wrote {out / 'gain_sweep.png'}")


if __name__ == "__main__":
    main()
