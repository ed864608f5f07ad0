"""A PD cascade written in Python, flying quadsmc's plants through the C++ closed loop.

    PYTHONPATH=build/release/python python3 examples/python/pd_controller.py [scenario.toml]

It prints how well the Python PD tracks the paper's trajectory next to the scenario's C++
controllers, then steps a ClosedLoop by hand. The controller is a plain class: quadsmc calls
it with (measurement, reference) at every control sample and flies the four numbers it returns
(u1 [N], u2, u3 [N], u4 [N m]: docs/model.md §2). docs/python.md says what it costs.
"""

from __future__ import annotations

import math
import pathlib
import sys
import tomllib

import numpy as np

import quadsmc

ROOT = pathlib.Path(__file__).resolve().parents[2]


class PD:
    """Position PD -> desired tilt -> attitude PD, for the paper's Euler-rate model (z up).

    The gains are natural frequencies and damping ratios: position wn = 2 rad/s, attitude
    wn = 12 rad/s, both damped at 0.8, the attitude loop six times faster than the position loop.
    """

    name = "python-pd"
    output = "inputs"

    def __init__(self, mass: float, gravity: float, inertia: tuple[float, float, float],
                 arm_length: float, yaw_input_coefficient: float = 1.0,
                 position_wn: float = 2.0, attitude_wn: float = 12.0, damping: float = 0.8,
                 max_tilt: float = 0.5) -> None:
        self.m, self.g = mass, gravity
        self.ix, self.iy, self.iz = inertia
        self.l, self.cy = arm_length, yaw_input_coefficient
        self.kp, self.kd = position_wn**2, 2 * damping * position_wn
        self.ka, self.kr = attitude_wn**2, 2 * damping * attitude_wn
        self.max_tilt = max_tilt

    @classmethod
    def for_scenario(cls, scenario: quadsmc.Scenario, **gains: float) -> "PD":
        """The PD for the nominal vehicle ([vehicle]) of a scenario's effective text."""
        eff = tomllib.loads(scenario.check())
        v = eff["vehicle"]
        return cls(v["mass"], v["gravity"], (v["inertia_x"], v["inertia_y"], v["inertia_z"]),
                   v["arm_length"], eff["model"].get("yaw_input_coefficient", 1.0), **gains)

    def __call__(self, m: quadsmc.Measurement, ref: quadsmc.Reference) -> tuple[float, ...]:
        a = (ref.acceleration + self.kp * (ref.position - m.position)
             + self.kd * (ref.velocity - m.velocity))
        phi, theta, psi = m.euler
        p, q, r = m.euler_rates
        u1 = self.m * (self.g + a[2]) / (math.cos(phi) * math.cos(theta))
        # Small-angle inversion of the translational rows (docs/model.md §2) at the current yaw.
        s, c = math.sin(psi), math.cos(psi)
        tilt = self.max_tilt
        theta_d = min(max((a[0] * c + a[1] * s) / self.g, -tilt), tilt)
        phi_d = min(max((a[0] * s - a[1] * c) / self.g, -tilt), tilt)
        yaw_error = math.remainder(ref.yaw - psi, math.tau)
        u2 = self.ix / self.l * (self.ka * (phi_d - phi) - self.kr * p)
        u3 = self.iy / self.l * (self.ka * (theta_d - theta) - self.kr * q)
        u4 = self.iz / self.cy * (self.ka * yaw_error + self.kr * (ref.yaw_rate - r))
        return (u1, u2, u3, u4)


def main() -> None:
    path = sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "scenarios" / "paper.toml")
    scenario = quadsmc.Scenario.load(path)
    pd = PD.for_scenario(scenario)
    results = quadsmc.run(scenario, scenario.controllers + [pd])
    print(f"{'controller':>12}  {'status':>10}  {'RMSE x [m]':>10}  {'RMSE z [m]':>10}  "
          f"{'wall [s]':>8}")
    for r in results:
        axes = r.metrics["windows"][0]["axes"]
        rmse = [axes[a]["rmse"] for a in ("x", "z")]
        text = [f"{v:10.4g}" if v is not None and r.completed else f"{'-':>10}" for v in rmse]
        print(f"{r.name:>12}  {r.status:>10}  {text[0]}  {text[1]}  {r.wall_time_s:8.3f}")

    loop = quadsmc.ClosedLoop(scenario, pd)  # the same flight, stepped from Python
    loop.run_until(10.0)
    print(f"t = {loop.time:.3f} s: position {np.round(loop.measurement.position, 3)}")


if __name__ == "__main__":
    main()
