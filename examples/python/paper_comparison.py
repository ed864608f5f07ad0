"""The paper's comparison (CSMC vs SOSMC vs ASOSMC) from Python, plotted with matplotlib.

    PYTHONPATH=build/release/python python3 examples/python/paper_comparison.py [--out DIR]

The same flights as `quadsmc run scenarios/paper.toml` (bit for bit: tests/python), their logs
as NumPy columns. Writes DIR/paper_comparison.png (default out/python/).
"""

from __future__ import annotations

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import quadsmc  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[2]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", default=str(ROOT / "scenarios" / "paper.toml"))
    parser.add_argument("--out", default="out/python")
    args = parser.parse_args()

    results = quadsmc.run(quadsmc.Scenario.load(args.scenario))
    print(f"{'controller':>10}  {'status':>9}  after-disturbance RMSE x, y, z [m]")
    for r in results:
        window = next((w for w in r.metrics["windows"] if w["name"] == "after_disturbance"), None)
        if r.completed and window is not None:
            rmse = ", ".join(f"{window['axes'][a]['rmse']:.4g}" for a in "xyz")
        else:
            rmse = r.message
        print(f"{r.name:>10}  {r.status:>9}  {rmse}")

    fig, axes = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)
    first = results[0].log
    axes[0, 0].plot(first["x_ref"], first["y_ref"], "k--", lw=1, label="reference")
    for r in results:
        log = r.log
        axes[0, 0].plot(log["x"], log["y"], lw=0.8, label=r.name)
        axes[0, 1].plot(log["t"], log["z"], lw=0.8, label=r.name)
        axes[1, 0].plot(log["t"], log["e_x"], lw=0.8, label=r.name)
        axes[1, 1].plot(log["t"], log["phi"], lw=0.8, label=r.name)
    axes[0, 1].plot(first["t"], first["z_ref"], "k--", lw=1, label="reference")
    for ax, (xl, yl) in zip(axes.flat, [("x [m]", "y [m]"), ("t [s]", "z [m]"),
                                        ("t [s]", "e_x [m]"), ("t [s]", "roll [rad]")]):
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(alpha=0.3)
    axes[0, 0].set_xlim(-5, 5)  # CSMC leaves at 48 s: its drift would set the scale
    axes[0, 0].set_ylim(-5, 5)
    axes[0, 0].set_aspect("equal")
    axes[1, 0].set_ylim(-3, 3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Kim et al. 2023: CSMC vs SOSMC vs ASOSMC, disturbance from 30 s")
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    fig.savefig(out / "paper_comparison.png", dpi=120)
    print(f"wrote {out / 'paper_comparison.png'}")


if __name__ == "__main__":
    main()
