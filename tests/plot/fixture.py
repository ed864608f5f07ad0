"""A synthetic quadsmc output folder, in the format `quadsmc run` writes (docs/outputs.md).

Short signals with known character: each controller tracks the circle with its own error
scale (CSMC worst, ASOSMC best), CSMC's attitude inputs carry an 80 Hz switching component
(chattering), a disturbance switches on at the onset, and z steps at 1 s. metrics.json is
computed here from those signals with plain numpy formulas (rectangle rule), independently
of the plotting code under test.
"""

from __future__ import annotations

import json
import math
import os

import numpy as np

G, MASS = 9.8, 0.0627
COLUMNS = (["t", "x", "y", "z", "phi", "theta", "psi", "vx", "vy", "vz", "p", "q", "r",
            "x_ref", "y_ref", "z_ref", "vx_ref", "vy_ref", "vz_ref",
            "phi_des", "theta_des", "psi_des",
            "e_x", "e_y", "e_z", "e_phi", "e_theta", "e_psi",
            "u1", "u2", "u3", "u4", "w1", "w2", "w3", "w4"]
           + [f"s{i}" for i in range(1, 7)] + [f"int{i}" for i in range(1, 7)]
           + [f"mu1_{i}" for i in range(1, 7)] + [f"mu2_{i}" for i in range(1, 7)]
           + ["d_x", "d_y", "d_z", "d_phi", "d_theta", "d_psi"])
AXES = ("x", "y", "z", "roll", "pitch", "yaw")
ERR = ("e_x", "e_y", "e_z", "e_phi", "e_theta", "e_psi")
# Error scale, chattering amplitude [N] and z overshoot fraction per law.
LAWS = {
    "csmc": (1.0, 2e-4, 0.02),
    "sosmc": (0.3, 0.0, 0.05),
    "asosmc": (0.05, 0.0, 0.20),
}
STEP_TIME, STEP_HEIGHT, BAND, HF_CUTOFF = 1.0, 1.5, 0.02, 10.0


def signals(law: str, duration: float, step: float, onset):
    scale, chatter, overshoot = LAWS.get(law, (0.5, 0.0, 0.05))
    n = int(round(duration / step)) + 1
    t = np.arange(n) * step
    gate = np.zeros(n) if onset is None else (t >= onset).astype(float)
    col = {"t": t}
    col["x_ref"], col["y_ref"] = 2 * np.sin(t), 2 * np.cos(t)
    col["z_ref"] = np.where(t >= STEP_TIME, STEP_HEIGHT, 0.0)
    col["vx_ref"], col["vy_ref"], col["vz_ref"] = 2 * np.cos(t), -2 * np.sin(t), 0 * t
    tau = np.maximum(t - STEP_TIME, 0.0)
    rate = 3.0 / scale ** 0.25  # better controllers settle faster
    z_resp = STEP_HEIGHT * (1 - np.exp(-rate * tau) * np.cos(rate * tau * 1.2))
    bump = np.sin(math.pi * np.minimum(tau / 0.5, 1.0)) * (tau < 0.5)  # a half-second hump
    z_resp += STEP_HEIGHT * overshoot * bump
    col["x"] = col["x_ref"] + scale * (0.4 * np.exp(-t) + 0.05 * gate * np.sin(0.5 * t))
    col["y"] = col["y_ref"] - scale * (1.5 * np.exp(-2 * t) + 0.05 * gate * np.sin(0.5 * t))
    col["z"] = np.where(t >= STEP_TIME, z_resp, 0.0) + scale * 0.01 * gate * np.sin(0.5 * t)
    col["phi_des"] = 0.2 * np.sin(t + 0.3)
    col["theta_des"] = 0.2 * np.cos(t + 0.3)
    col["psi_des"] = 0 * t
    for a, d in (("phi", "phi_des"), ("theta", "theta_des"), ("psi", "psi_des")):
        col[a] = col[d] + scale * (0.05 * np.exp(-t) * np.sin(3 * t)
                                   + 0.02 * gate * np.cos(math.pi * t))
    for a, v in (("x", "vx"), ("y", "vy"), ("z", "vz"), ("phi", "p"), ("theta", "q"),
                 ("psi", "r")):
        col[v] = np.gradient(col[a], step)
    pairs = (("x", "x_ref"), ("y", "y_ref"), ("z", "z_ref"), ("phi", "phi_des"),
             ("theta", "theta_des"), ("psi", "psi_des"))
    for e, (a, r) in zip(ERR, pairs):
        col[e] = col[a] - col[r]
    switching = chatter * np.sign(np.sin(2 * math.pi * 80.0 * t + 0.1))
    col["u1"] = MASS * G * (1 + 0.1 * np.sin(t)) + 0.2 * np.exp(-3 * tau) * (t >= STEP_TIME)
    col["u2"] = 1e-3 * np.sin(t) * (1 + scale) + switching
    col["u3"] = 1e-3 * np.cos(t) * (1 + scale) - switching
    col["u4"] = 1e-5 * np.sin(0.5 * t) * scale + 0.5 * switching * 1e-2
    for i in range(1, 5):
        col[f"w{i}"] = np.sqrt(np.maximum(col["u1"] / (4 * 0.011), 0.0))
    eps = np.array([0.65, 0.65, 0.65, 0.5, 0.5, 0.5])
    for i, e in enumerate(ERR, start=1):
        s = 2.5 * col[e] + np.gradient(col[e], step)
        col[f"s{i}"] = s
        col[f"int{i}"] = -np.cumsum(np.sign(s)) * step * 0.01
        if law == "asosmc":
            den = eps[i - 1] + (1 - eps[i - 1]) * np.exp(-np.abs(s))
            col[f"mu1_{i}"] = 1.0 / den
            col[f"mu2_{i}"] = (1 - np.exp(-np.abs(s))) / den
        else:
            col[f"mu1_{i}"] = 0 * t
            col[f"mu2_{i}"] = 0 * t
    for a in ("d_x", "d_y", "d_z"):
        col[a] = gate * 0.5 * np.sin(0.5 * t)
    for a in ("d_phi", "d_theta", "d_psi"):
        col[a] = gate * 0.25 * np.cos(math.pi * t)
    return col


def hf_share(u: np.ndarray, step: float) -> float:
    x = u - u.mean()
    p = np.abs(np.fft.rfft(x)) ** 2
    f = np.fft.rfftfreq(x.size, step)
    total = p[1:].sum()
    return float(p[f > HF_CUTOFF].sum() / total) if total > 0 else 0.0


def window_metrics(col, name, t0, t1, end, step):
    t = col["t"]
    keep = (t >= t0) & ((t < t1) | (t1 >= end))
    if not keep.any():
        keep = np.zeros_like(t, dtype=bool)
    tw = t[keep]
    w = {"name": name, "t_start": t0, "t_end": t1, "complete": bool(end >= t1 - 1e-12),
         "samples": int(keep.sum()), "axes": {}, "inputs": {}}
    for axis, e in zip(AXES, ERR):
        v = col[e][keep]
        if v.size == 0:
            w["axes"][axis] = {"rmse": None, "iae": None, "itae": None, "max_abs": None}
            continue
        w["axes"][axis] = {"rmse": float(np.sqrt(np.mean(v ** 2))),
                           "iae": float(np.sum(np.abs(v)) * step),
                           "itae": float(np.sum(tw * np.abs(v)) * step),
                           "max_abs": float(np.max(np.abs(v)))}
    length = max(min(t1, end) - t0, step)
    for u in ("u1", "u2", "u3", "u4"):
        v = col[u][keep]
        if v.size < 2:
            w["inputs"][u] = {"effort": None, "total_variation_rate": None,
                              "hf_power_share": None}
            continue
        w["inputs"][u] = {"effort": float(np.sum(v ** 2) * step),
                          "total_variation_rate": float(np.sum(np.abs(np.diff(v))) / length),
                          "hf_power_share": hf_share(v, step)}
    return w


def z_step(col, end_judge):
    t, z = col["t"], col["z"]
    keep = (t >= STEP_TIME) & (t < end_judge)
    if not keep.any():
        return {"applicable": False, "settled": False, "settling_time": None,
                "overshoot_percent": None}
    outside = np.abs(z[keep] - STEP_HEIGHT) > BAND * STEP_HEIGHT
    tk = t[keep]
    settled = not bool(outside[-1])
    settling = None
    if settled:
        settling = float(tk[np.flatnonzero(outside)[-1] + 1] - STEP_TIME) if outside.any() else 0.0
    overshoot = 100.0 * max(float(z[keep].max()) - STEP_HEIGHT, 0.0) / STEP_HEIGHT
    return {"applicable": True, "settled": settled,
            "settling_time": settling, "overshoot_percent": overshoot}


def make_outdir(path: str, duration: float = 6.0, step: float = 0.005, onset=3.0,
                controllers=(("csmc", "csmc"), ("sosmc", "sosmc"), ("asosmc", "asosmc")),
                diverge=None, manifest: bool = True) -> dict:
    """Writes <controller>.csv, metrics.json and manifest.json into path; returns the metrics.

    diverge: optional (controller name, time [s]): that run's CSV stops there, as a
    diverged run's does.
    """
    os.makedirs(path, exist_ok=True)
    runs = []
    for name, law in controllers:
        col = signals(law, duration, step, onset)
        end = duration
        status, divergence = "completed", None
        if diverge and diverge[0] == name:
            end = diverge[1]
            keep = col["t"] <= end + 1e-12
            col = {k: v[keep] for k, v in col.items()}
            status = "diverged"
            divergence = {"time": end, "reason": "attitude_limit",
                          "message": f"diverged at t = {end:g} s: attitude beyond limit"}
        data = np.column_stack([col[c] for c in COLUMNS])
        np.savetxt(os.path.join(path, f"{name}.csv"), data, fmt="%.17g", delimiter=",",
                   header=",".join(COLUMNS), comments="")
        windows = [window_metrics(col, "whole", 0.0, duration, end, step)]
        if onset is not None:
            windows.append(window_metrics(col, "before_disturbance", 0.0, onset, end, step))
            windows.append(window_metrics(col, "after_disturbance", onset, duration, end, step))
        runs.append({"controller": name, "law": law, "status": status, "end_time": end,
                     "divergence": divergence, "windows": windows,
                     "z_step": z_step(col, onset if onset is not None else duration)})
    metrics = {"scenario": "fixture", "duration": duration, "disturbance_onset": onset,
               "step": step, "runs": runs}
    with open(os.path.join(path, "metrics.json"), "w", encoding="utf-8") as f:
        json.dump(metrics, f, indent=2)
    if manifest:
        # Keys and values as `quadsmc run` records them (docs/model.md §13 options in force).
        options = {"model.gravity": "z-up", "model.pitch_gyro": "physical",
                   "model.yaw_drag": "control-law", "disturbance.onset": onset or 0.0,
                   "reference.kind": "paper", "reference.angular_frequency": 1.0,
                   "simulation.integrator": "ode3", "simulation.step": step,
                   "simulation.duration": duration, "vehicle.preset": "paper"}
        for name, law in controllers:
            options[f"controllers.{name}.law"] = law
            options[f"controllers.{name}.error_term"] = "rate-error"
            if law == "asosmc":
                options[f"controllers.{name}.mu2_form"] = "ratio"
        options["metrics.hf_cutoff_hz"] = HF_CUTOFF
        with open(os.path.join(path, "manifest.json"), "w", encoding="utf-8") as f:
            json.dump({"quadsmc_version": "0.1.0", "git_commit": "0000000",
                       "scenario_name": "fixture", "scenario_hash": "abc123",
                       "scenario": {"name": "fixture", "simulation": {"duration": duration}},
                       "options": options}, f, indent=2)
    return metrics
