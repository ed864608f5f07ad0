#!/usr/bin/python3
"""Writes the fair-tuning scenarios (docs/tuning.md): every controller of the baselines with the
same budget, objective and kind of freedom, on the flight of another scenario file.

usage: python3 tools/tune/fair_scenarios.py      (rewrites scenarios/tune-fair*.toml)
"""
import os

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
AXES = ["x", "y", "roll", "pitch"]

# Each sliding-mode law's two gains per channel, and their preset values on x, y, roll, pitch.
SMC = {
    "csmc": {"switching_gain": [0.05, 0.05, 0.001, 0.001], "surface_slope": [2.5] * 4},
    "sosmc": {"alpha": [0.05, 0.05, 0.001, 0.001], "gamma": [0.05, 0.05, 0.4, 0.4]},
    "asosmc": {"alpha": [0.05, 0.05, 0.001, 0.001], "gamma": [0.05, 0.05, 0.4, 0.4]},
    "csmc-bl": {"switching_gain": [1.0, 1.0, 0.75, 0.75], "surface_slope": [2.5] * 4},
    "ntsmc": {"switching_gain": [1.0, 1.0, 0.75, 0.75], "surface_slope": [2.5] * 4},
}
OTHERS = {
    "pid": [("position_gain[0]", 0.95), ("position_gain[1]", 0.95), ("velocity_p[0]", 1.8),
            ("velocity_p[1]", 1.8), ("attitude_gain[0]", 4.0), ("attitude_gain[1]", 4.0),
            ("rate_p[0]", 0.15), ("rate_p[1]", 0.15)],
    "se3": [("position_gain[0]", 6.5), ("position_gain[1]", 6.5), ("velocity_gain[0]", 4.0),
            ("velocity_gain[1]", 4.0), ("attitude_gain", 544.0), ("rate_gain", 46.64)],
}
RANGE = 100.0  # every gain searched from preset / RANGE to preset * RANGE, on a log scale


def gains():
    out = {}
    for c, keys in SMC.items():
        out[c] = [("%s.%s" % (k, a), v[i]) for k, v in keys.items() for i, a in enumerate(AXES)]
    out.update(OTHERS)
    return out


def flight_of(path, plant_model=None):
    """The tables of a scenario file from [vehicle] up to its controllers."""
    text = open(os.path.join(ROOT, path)).read()
    head = text[text.index("[vehicle]"):text.index("[[controllers]]")]
    if plant_model is not None:
        head = head.replace('model = "euler-rate"', 'model = "%s"' % plant_model)
        assert 'model = "%s"' % plant_model in head
    return head.rstrip() + "\n"


def write(dst, name, desc, where, head):
    out = ["""# With equal tuning effort, which controller wins %s? (docs/tuning.md)
#
# The paper tuned its own law and gave the others fixed gains. Here every controller of
# scenarios/baselines.toml gets the same budget (500 evaluations of pagmo's CMA-ES, seed 1), the
# same objective (the sum of the six RMSEs after the disturbance onset, x, y, z in m and roll,
# pitch, yaw in rad: the rows of the paper's comparison) and the same freedom: the gains of its
# horizontal position loop and of its roll and pitch loops (eight gains; SE(3)'s attitude gains
# are two scalars, so six), each searched on a log scale from 1/100 to 100 times its preset
# value. Run:
#   quadsmc tune %s        (out/%s-tune/, a few minutes on 2 cores)
#   quadsmc run out/%s-tune/tuned.toml   (every controller with its tuned gains)
# Written by tools/tune/fair_scenarios.py. Format of [tune]: docs/tuning.md.
name = "%s"
description = "%s"

""" % (where, dst, name, name, name, desc) + head]
    table = gains()
    for c in table:
        out.append('\n[[controllers]]\npreset = "%s"\n' % c)
    out.append("""
[tune]
algorithm = "cmaes"
budget = 500                 # evaluations per controller
seed = 1
penalty = 1000.0             # a diverged flight costs 1000 to 2000 (earlier costs more)
""")
    for a in ["x", "y", "z", "roll", "pitch", "yaw"]:
        out.append('\n[[tune.objective]]\nmetric = "after_disturbance.%s.rmse"\n' % a)
    for c, gs in table.items():
        out.append("\n# %s\n" % c)
        for k, v in gs:
            out.append('[[tune.gain]]\nkey = "controllers.%s.%s"\nmin = %r\nmax = %r\nscale = "log"\n'
                       % (c, k, v / RANGE, v * RANGE))
    with open(os.path.join(ROOT, dst), "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    write("scenarios/tune-fair.toml", "tune-fair",
          "Every controller of the baselines tuned with the same budget on the paper's flight",
          "on the paper's flight", flight_of("scenarios/paper.toml"))
    write("scenarios/tune-fair-rigid.toml", "tune-fair-rigid",
          "The same fair tuning on the Mambo as a rigid body with lagging, saturating rotors",
          "on the Mambo as a rigid body with lagging, saturating rotors",
          flight_of("scenarios/realism-ladder.toml", plant_model="rigid-body"))
