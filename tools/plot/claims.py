"""The paper's conclusions as rules on a run's metrics (pure functions, standard library only).

evaluate_claims(metrics) takes the parsed metrics.json of one `quadsmc run` and returns one
Claim per conclusion of the paper's Section 5 and Conclusions. Every verdict is computed from
those metrics; nothing here knows what the paper's scenario "should" give.

Which runs are compared: the ASOSMC run is the run named "asosmc" with law "asosmc", else the
first run with law "asosmc" (other ASOSMC variants are not competitors). Its competitors are
every run with law "csmc" or "sosmc". The CSMC and SOSMC runs of claims 3 and 4 are chosen the
same way as the ASOSMC run.

Diverged runs: for the tracking claims (1, 2) a diverged ASOSMC run means "not reproduced" and
a diverged competitor counts as worse than any completed run (it did not track). The chattering
claim (3) is judged on Fig. 6's zoomed window, which every compared run must cover; it is not
applicable otherwise. The step claims (4, 5) use the z-step record as written.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

REPRODUCED = "reproduced"
NOT_REPRODUCED = "not reproduced"
NOT_APPLICABLE = "not applicable"

# Claim 3: CSMC "chatters" when at least one attitude input has this share of its AC power
# above the metrics' high-frequency cutoff (10 Hz by default). A smooth input tracking the
# paper's 0.16 Hz trajectory and 0.5 Hz disturbance has essentially none.
CHATTER_HF_SHARE = 0.01
# Claim 5: the initial z movement is "large" when z overshoots the step by more than this
# percentage of the step height.
LARGE_Z_OVERSHOOT_PERCENT = 10.0

ATTITUDE_AXES = ("roll", "pitch", "yaw")
POSITION_AXES = ("x", "y", "z")
ATTITUDE_INPUTS = ("u2", "u3", "u4")


@dataclass(frozen=True)
class Claim:
    key: str  # "1" .. "5"
    statement: str  # the paper's conclusion, in short
    source: str  # where the paper states it
    rule: str  # how it is judged from the metrics
    verdict: str  # REPRODUCED, NOT_REPRODUCED or NOT_APPLICABLE
    evidence: str  # the numbers the verdict rests on, or why it is not applicable


def _num(value):
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def _fmt(value) -> str:
    return "n/a" if value is None else f"{value:.3g}"


def _runs(metrics: dict) -> list:
    runs = metrics.get("runs")
    return [r for r in runs if isinstance(r, dict)] if isinstance(runs, list) else []


def _pick(metrics: dict, law: str):
    """The run representing `law`: the one named after it, else the first of that law."""
    runs = [r for r in _runs(metrics) if r.get("law") == law]
    for r in runs:
        if r.get("controller") == law:
            return r
    return runs[0] if runs else None


def _window(run: dict, name: str):
    for w in run.get("windows", []) or []:
        if isinstance(w, dict) and w.get("name") == name:
            return w
    return None


def _diverged(run: dict) -> bool:
    return run.get("status") != "completed"


def _divergence_text(run: dict) -> str:
    t = run_end(run)
    return f"{run.get('controller')} diverged" + ("" if t is None else f" at t = {t:.4g} s")


def _axis_stat(run: dict, window_name: str, axis: str, stat: str):
    w = _window(run, window_name)
    if w is None:
        return None
    axes = w.get("axes")
    if not isinstance(axes, dict) or not isinstance(axes.get(axis), dict):
        return None
    return _num(axes[axis].get(stat))


def _input_stat(run: dict, window_name: str, name: str, stat: str):
    w = _window(run, window_name)
    if w is None:
        return None
    inputs = w.get("inputs")
    if not isinstance(inputs, dict) or not isinstance(inputs.get(name), dict):
        return None
    return _num(inputs[name].get(stat))


def run_end(run: dict):
    """The last simulated instant: the divergence time of a diverged run, else end_time."""
    div = run.get("divergence")
    t = _num(div.get("time")) if isinstance(div, dict) else None
    return t if t is not None else _num(run.get("end_time"))


def window_complete(run: dict, w) -> bool:
    """Whether the run covered the whole window (its metrics are then valid).

    A completed run covers its windows unless a window says "complete": false. A diverged run
    covers a window when its end (the divergence time) is at or after the window's t_end,
    whatever the flag says: a run that diverged at 48 s covered 0-30 s. Without those times
    the flag decides.
    """
    if not isinstance(w, dict):
        return False
    if not _diverged(run):
        return w.get("complete") is not False
    end, t_end = run_end(run), _num(w.get("t_end"))
    if end is not None and t_end is not None:
        return end >= t_end
    return w.get("complete") is True


def _lowest_on_axes(metrics: dict, window_name: str, axes: tuple, stat: str):
    """(verdict, evidence): is ASOSMC's `stat` the lowest of the compared runs on every axis?"""
    asosmc = _pick(metrics, "asosmc")
    if asosmc is None:
        return NOT_APPLICABLE, "no run with law asosmc"
    rivals = [r for r in _runs(metrics) if r.get("law") in ("csmc", "sosmc")]
    if not rivals:
        return NOT_APPLICABLE, "no CSMC or SOSMC run to compare with"
    name = asosmc.get("controller")
    if _diverged(asosmc):  # it did not track
        return NOT_REPRODUCED, _divergence_text(asosmc)
    if _window(asosmc, window_name) is None:
        return NOT_APPLICABLE, f"{name} has no metrics window '{window_name}'"
    failed = [r for r in rivals if _diverged(r)]  # worse than any completed run
    valid = [r for r in rivals if r not in failed]
    parts, ok = [], True
    for axis in axes:
        mine = _axis_stat(asosmc, window_name, axis, stat)
        if mine is None:
            return NOT_APPLICABLE, f"{name}: {window_name} {axis} {stat} missing"
        others = []
        for r in valid:
            value = _axis_stat(r, window_name, axis, stat)
            if value is None:
                return NOT_APPLICABLE, f"{r.get('controller')}: {window_name} {axis} {stat} missing"
            others.append((r.get("controller"), value))
        best = all(mine < v for _, v in others)
        ok = ok and best
        text = ", ".join(f"{n} {_fmt(v)}" for n, v in others)
        mark = "lowest" if best else "NOT lowest"
        parts.append(f"{axis}: {name} {_fmt(mine)} ({mark})" + (f" vs {text}" if text else ""))
    evidence = "; ".join(parts)
    if failed:
        evidence += "; counted as worse: " + ", ".join(_divergence_text(r) for r in failed)
    return (REPRODUCED if ok else NOT_REPRODUCED), evidence


def claim_attitude_under_disturbance(metrics: dict) -> Claim:
    rule = ("ASOSMC's RMSE after the disturbance onset (window after_disturbance) is lower than "
            "that of every CSMC and SOSMC run on roll, pitch and yaw. A diverged ASOSMC run is "
            "not reproduced; a diverged competitor counts as worse.")
    if _num(metrics.get("disturbance_onset")) is None:
        verdict, evidence = NOT_APPLICABLE, "no disturbance in this scenario"
    else:
        verdict, evidence = _lowest_on_axes(metrics, "after_disturbance", ATTITUDE_AXES, "rmse")
    return Claim("1", "ASOSMC tracks attitude best under the disturbance",
                 "Sec. 5, Figs. 4-5", rule, verdict, evidence)


def _better_after_onset(metrics: dict, axes: tuple) -> str:
    """Where a competitor holds an axis better than ASOSMC after the disturbance onset.

    The whole-run verdict can hide it (the start-up transient dominates the whole run), so the
    evidence says it: "" when ASOSMC is lowest on every axis there, or when there is no such window.
    """
    asosmc = _pick(metrics, "asosmc")
    if asosmc is None or _diverged(asosmc):
        return ""
    window = "after_disturbance"
    if _window(asosmc, window) is None:
        return ""
    name = asosmc.get("controller")
    rivals = [r for r in _runs(metrics) if r.get("law") in ("csmc", "sosmc")
              and window_complete(r, _window(r, window))]
    parts = []
    for axis in axes:
        mine = _axis_stat(asosmc, window, axis, "rmse")
        if mine is None:
            continue
        for r in rivals:
            value = _axis_stat(r, window, axis, "rmse")
            if value is not None and value < mine:
                parts.append(f"{r.get('controller')} holds {axis} better: {_fmt(value)} vs "
                             f"{name} {_fmt(mine)}")
    if not parts:
        return ""
    return f"; but after the disturbance onset (window {window}) " + "; ".join(parts)


def claim_position_best(metrics: dict) -> Claim:
    rule = ("ASOSMC's RMSE over the whole run (window whole) is lower than that of every CSMC "
            "and SOSMC run on x, y and z. A diverged ASOSMC run is not reproduced; a diverged "
            "competitor counts as worse. The evidence also names any axis a competitor holds "
            "better after the disturbance onset.")
    verdict, evidence = _lowest_on_axes(metrics, "whole", POSITION_AXES, "rmse")
    if verdict != NOT_APPLICABLE:
        evidence += _better_after_onset(metrics, POSITION_AXES)
    return Claim("2", "ASOSMC tracks position best", "Sec. 5, Fig. 4; Conclusions", rule,
                 verdict, evidence)


def claim_chattering(metrics: dict, chattering: dict | None = None) -> Claim:
    """Claim 3, judged where Fig. 6 looks: the zoomed window after the onset (30-32 s).

    chattering: input metrics of that window computed from the CSV time series, as
    {"window": (t0, t1), "runs": {controller: {u: {"total_variation_rate", "hf_power_share"}}
    or None when the run does not cover the window}}. Without it the window
    after_disturbance of metrics.json is used. The whole run and the window before the onset
    are not: they contain the start-up transient and the z step, whose input swings are not
    chattering.
    """
    rule = (f"On the zoomed window of Fig. 6 (the disturbance onset + 2 s, 30-32 s in the paper; "
            f"computed from the CSV time series with the metrics' definitions, or, without them, "
            f"the window after_disturbance of metrics.json), which every compared run must "
            f"cover: CSMC chatters (its high-frequency power share, the AC power above the "
            f"metrics' cutoff, exceeds {CHATTER_HF_SHARE:g} on at least one attitude input u2, "
            "u3, u4), and SOSMC and ASOSMC reduce it (their total variation rate, the amount of "
            "switching per second, is below CSMC's on each of u2, u3, u4).")
    statement = "CSMC chatters; SOSMC and ASOSMC reduce chattering"
    source = "Sec. 5, Fig. 6"
    csmc = _pick(metrics, "csmc")
    reducers = [r for r in (_pick(metrics, "sosmc"), _pick(metrics, "asosmc")) if r is not None]
    if csmc is None or not reducers:
        missing = "csmc" if csmc is None else "sosmc and asosmc"
        return Claim("3", statement, source, rule, NOT_APPLICABLE, f"no run with law {missing}")
    runs = [csmc] + reducers
    names = [r.get("controller") for r in runs]
    share, tv = {}, {}
    if isinstance(chattering, dict) and isinstance(chattering.get("runs"), dict):
        t0, t1 = chattering.get("window", (None, None))
        where = f"window {_fmt(_num(t0))}-{_fmt(_num(t1))} s (from the CSV)"
        for r in runs:
            inputs = chattering["runs"].get(r.get("controller"))
            if not isinstance(inputs, dict):
                why = _divergence_text(r) if _diverged(r) else "no time series"
                return Claim("3", statement, source, rule, NOT_APPLICABLE,
                             f"{r.get('controller')} does not cover the {where} ({why})")
            for u in ATTITUDE_INPUTS:
                m = inputs.get(u) if isinstance(inputs.get(u), dict) else {}
                share[(r.get("controller"), u)] = _num(m.get("hf_power_share"))
                tv[(r.get("controller"), u)] = _num(m.get("total_variation_rate"))
    else:
        where = "window after_disturbance"
        if _num(metrics.get("disturbance_onset")) is None:
            return Claim("3", statement, source, rule, NOT_APPLICABLE,
                         "no disturbance (no window after_disturbance) and no time series")
        for r in runs:
            if not window_complete(r, _window(r, "after_disturbance")):
                why = _divergence_text(r) if _diverged(r) else "window missing"
                return Claim("3", statement, source, rule, NOT_APPLICABLE,
                             f"{r.get('controller')} does not cover the {where} ({why})")
            for u in ATTITUDE_INPUTS:
                share[(r.get("controller"), u)] = _input_stat(r, "after_disturbance", u,
                                                              "hf_power_share")
                tv[(r.get("controller"), u)] = _input_stat(r, "after_disturbance", u,
                                                           "total_variation_rate")
    for key in share:
        if share[key] is None or tv[key] is None:
            return Claim("3", statement, source, rule, NOT_APPLICABLE,
                         f"{key[0]}: {where} {key[1]} metrics missing")
    cname = csmc.get("controller")
    chatters = any(share[(cname, u)] > CHATTER_HF_SHARE for u in ATTITUDE_INPUTS)
    reduced = all(tv[(r.get("controller"), u)] < tv[(cname, u)]
                  for r in reducers for u in ATTITUDE_INPUTS)
    parts = [f"{u}: " + ", ".join(f"{n} {_fmt(share[(n, u)])}/{_fmt(tv[(n, u)])}" for n in names)
             for u in ATTITUDE_INPUTS]
    evidence = (f"{where}, hf power share/total variation rate [N/s, N m/s] "
                + "; ".join(parts)
                + f". CSMC chatters (share > {CHATTER_HF_SHARE:g}): {'yes' if chatters else 'no'}"
                + f"; reduced on every input: {'yes' if reduced else 'no'}")
    if len(reducers) == 1:
        evidence += f" (only {reducers[0].get('controller')} compared)"
    verdict = REPRODUCED if chatters and reduced else NOT_REPRODUCED
    return Claim("3", statement, source, rule, verdict, evidence)


def _step(run: dict) -> dict:
    step = run.get("z_step")
    return step if isinstance(step, dict) else {}


def claim_faster_than_sosmc(metrics: dict) -> Claim:
    rule = ("After the z reference step, ASOSMC settles into the settling band sooner than "
            "SOSMC (z_step.settling_time); a run that never settles counts as slowest. Not "
            "applicable without a z step or when neither run settles.")
    statement = "ASOSMC responds faster than SOSMC"
    source = "Sec. 4 (after Eq. 11), Sec. 5"
    asosmc, sosmc = _pick(metrics, "asosmc"), _pick(metrics, "sosmc")
    if asosmc is None or sosmc is None:
        missing = "asosmc" if asosmc is None else "sosmc"
        return Claim("4", statement, source, rule, NOT_APPLICABLE, f"no run with law {missing}")
    steps = {}
    for r in (asosmc, sosmc):
        step = _step(r)
        if step.get("applicable") is not True:
            return Claim("4", statement, source, rule, NOT_APPLICABLE,
                         f"{r.get('controller')}: no z step to judge (z_step.applicable false)")
        t = _num(step.get("settling_time"))
        steps[r.get("controller")] = t if step.get("settled") is True else None
    a, s = steps[asosmc.get("controller")], steps[sosmc.get("controller")]
    evidence = "settling time " + ", ".join(
        f"{n} {'not settled' if v is None else f'{v:.3g} s'}" for n, v in steps.items())
    if a is None and s is None:
        return Claim("4", statement, source, rule, NOT_APPLICABLE, evidence + " (neither settled)")
    faster = a is not None and (s is None or a < s)
    return Claim("4", statement, source, rule, REPRODUCED if faster else NOT_REPRODUCED, evidence)


def claim_large_initial_z(metrics: dict) -> Claim:
    rule = (f"ASOSMC's z overshoot after the z reference step (z_step.overshoot_percent) exceeds "
            f"{LARGE_Z_OVERSHOOT_PERCENT:g} % of the step height. Not applicable without a z step.")
    statement = "A large initial movement along z (large initial hovering force)"
    source = "Sec. 5, Figs. 3-4"
    asosmc = _pick(metrics, "asosmc")
    if asosmc is None:
        return Claim("5", statement, source, rule, NOT_APPLICABLE, "no run with law asosmc")
    if _step(asosmc).get("applicable") is not True:
        return Claim("5", statement, source, rule, NOT_APPLICABLE,
                     f"{asosmc.get('controller')}: no z step to judge")
    parts = []
    for r in _runs(metrics):
        step = _step(r)
        if step.get("applicable") is True:
            parts.append(f"{r.get('controller')} {_fmt(_num(step.get('overshoot_percent')))} %")
    overshoot = _num(_step(asosmc).get("overshoot_percent"))
    evidence = "z overshoot " + ", ".join(parts)
    if overshoot is None:
        return Claim("5", statement, source, rule, NOT_APPLICABLE,
                     evidence + f" ({asosmc.get('controller')} overshoot missing)")
    if _diverged(asosmc):
        evidence += "; " + _divergence_text(asosmc)
    verdict = REPRODUCED if overshoot > LARGE_Z_OVERSHOOT_PERCENT else NOT_REPRODUCED
    return Claim("5", statement, source, rule, verdict, evidence)


def evaluate_claims(metrics: dict, chattering: dict | None = None) -> list:
    """The five claims, in order, judged on one run's metrics.json (parsed).

    chattering: optional input metrics of Fig. 6's zoomed window from the time series (see
    claim_chattering); claim 3 falls back to metrics.json without it.
    """
    return [claim_attitude_under_disturbance(metrics), claim_position_best(metrics),
            claim_chattering(metrics, chattering), claim_faster_than_sosmc(metrics),
            claim_large_initial_z(metrics)]
