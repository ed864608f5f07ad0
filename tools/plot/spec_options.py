"""docs/model.md §13: each ambiguity's paper-literal reading, the SPEC default, and the value in force.

manifest.json "options" maps the key path of every §13 option in force to its value
("model.gravity": "z-up", "controllers.asosmc.mu2_form": "ratio", ...; the names of
`quadsmc list`). SPEC13 assigns each key to its §13 item and says which values read the paper
literally. An item is then
  - "differs from the paper's text" when a value in force is not a literal reading,
  - "paper silent" when the paper does not state it (whatever value is chosen),
  - "paper-literal" otherwise.
Standard library only.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass

LITERAL = "paper-literal"
DIFFERS = "differs from the paper's text"
SILENT = "paper silent (a choice)"
UNKNOWN = "not in manifest"

_CTRL = r"controllers\.[^.]+\."
# Sentinel: any value of the key is consistent with the paper (it only says what is shown).
ANY = None


@dataclass(frozen=True)
class SpecItem:
    number: int
    item: str
    paper_literal: str  # what the paper's text says
    spec_default: str
    keys: tuple  # ((regex fully matching the key path, literal values or ANY or ()), ...)
    silent: bool = False  # the paper does not state this item

    def literal_values(self, key: str):
        for pattern, values in self.keys:
            if re.fullmatch(pattern, key):
                return values
        raise KeyError(key)

    def owns(self, key: str) -> bool:
        return any(re.fullmatch(pattern, key) for pattern, _ in self.keys)


SPEC13 = (
    SpecItem(1, "Gravity sign in z''", "+g", "-g (z up)",
             ((r"model\.gravity", ("paper-literal",)),)),
    SpecItem(2, "Pitch gyroscopic sign", "-(J_r/I_y) p w", "+(J_r/I_y) p w (physical)",
             ((r"model\.pitch_gyro", ("paper-literal",)),)),
    SpecItem(3, "Yaw input", "(c/I_z) u3, c undefined", "(c/I_z) u4 with c = 1",
             ((r"model\.yaw_input_coefficient", ()),)),
    SpecItem(4, "Yaw drag form", "r6 l/I_z in the plant, k6/I_z in the control law",
             "r6/I_z in plant and controller",
             ((r"model\.yaw_drag", ("with-arm",)), (_CTRL + r"yaw_drag", ("control-law",)))),
    SpecItem(5, "Mixer signs and rotor numbering", "not stated (the signs are lost)",
             "docs/model.md §3 plus convention, w^2 clamped at 0",
             ((r"model\.mixer\..*", ANY),), silent=True),
    SpecItem(6, "Equivalent-control error term", "-c e", "-c e' (rate error)",
             ((_CTRL + r"error_term", ("paper-literal",)),)),
    SpecItem(7, "beta term", "beta mu1(t) (no s)", "beta mu1(s) s",
             ((r"control\.beta_term", ()),)),
    SpecItem(8, "gamma term", "integral sign lost; prose: an integration term",
             "integrated, z(0) = 0", ((r"control\.gamma_term", ANY),), silent=True),
    SpecItem(9, "mu1 form", "tokens of [eps + (1-eps) e^-|s|]^-1", "[eps + (1-eps) e^-|s|]^-1",
             ((_CTRL + r"mu1_form", ("inverted",)), (_CTRL + r"mu_shape\..*", (1.0,)))),
    SpecItem(10, "mu2 form", "[eps + (eps-1) e^-|s|]^-1", "(1-e^-|s|)/[eps + (1-eps) e^-|s|]",
             ((_CTRL + r"mu2_form", ("paper-literal",)),)),
    SpecItem(11, "Table 2 gain mapping", "K31..K33 in the index order of Eq. 11 (weak)",
             "alpha = K31, gamma = K32, beta = K33",
             ((_CTRL + r"preset", ("csmc", "sosmc", "asosmc-beta-k32")),)),
    SpecItem(12, "Gain units", "inside the brackets", "inside the brackets",
             ((r"control\.gain_units", ("inside-brackets",)),)),
    SpecItem(13, "Desired-angle derivatives", "not stated", "backward difference, initial 0",
             ((_CTRL + r"desired_derivative", ANY), (_CTRL + r"filter_natural_frequency", ANY)),
             silent=True),
    SpecItem(14, "u1 angles", "actual phi, theta", "actual phi, theta",
             ((_CTRL + r"thrust_angles", ("actual",)),)),
    SpecItem(15, "Disturbance units", "not stated", "additive accelerations",
             ((r"model\.disturbance_mode", ANY),), silent=True),
    SpecItem(16, "Disturbance timing", "0.5 sin(0.5t), 0.25 cos(pi t), introduced at 30 s",
             "gated by H(t - 30), not shifted",
             ((r"disturbance\.preset", ("paper",)), (r"disturbance\.onset", (30.0,)),
              (r"disturbance\.time_shifted", ANY), (r"disturbance\.extra_components", (0.0,)))),
    SpecItem(17, "Disturbance signs", "+ (a minus may be lost)", "+",
             ((r"disturbance\.scale", (1.0,)),)),
    SpecItem(18, "Trajectory and its frequency", "2 sin(wt), 2 cos(wt), w not stated", "1 rad/s",
             ((r"reference\.kind", ("paper",)), (r"reference\.angular_frequency", ANY)),
             silent=True),
    SpecItem(19, "z step time", "not stated", "1 s", ((r"reference\.step_time", ANY),),
             silent=True),
    SpecItem(20, "Initial state", "not stated", "all zero", ((r"initial", ANY),), silent=True),
    SpecItem(21, "Integrator / solver", "ODE3, h = 0.005 s, 60 s", "ODE3, h = 0.005 s, 60 s",
             ((r"simulation\.integrator", ("ode3",)), (r"simulation\.step", (0.005,)),
              (r"simulation\.duration", (60.0,)))),
    SpecItem(22, "Controller timing", "not stated", "ZOH at Ts = 0.005 s",
             ((r"simulation\.timing", ANY), (r"simulation\.control_period", ANY)), silent=True),
    SpecItem(23, "sgn(0)", "not stated", "0", ((r"control\.sgn_zero", ANY),), silent=True),
    SpecItem(24, "Angle limits", "roll/pitch in [-90, 90] deg, yaw in [-180, 180] deg (how "
             "enforced: not stated)", "arctan range; yaw wrapped",
             ((_CTRL + r"angle_limits", ANY),), silent=True),
    SpecItem(25, "Guards", "none", "u_z >= u_min > 0, |c phi c theta| >= delta",
             ((_CTRL + r"guards\..*", (False,)),)),
    SpecItem(26, "Parameter preset", "Table 1 as printed", "Table 1 as printed",
             ((r"vehicle\.preset", ("paper",)), (r"plant\.differs_from_vehicle", (False,)))),
    SpecItem(27, "Attitude model", "Euler-rate simplified model", "Euler-rate simplified model",
             ((r"model\.equations", ("euler-rate",)),)),
)


def value_text(value) -> str:
    """An option value as the report prints it."""
    if isinstance(value, str):
        return value
    return json.dumps(value)


def _is_literal(value, literal_values) -> bool:
    if literal_values is ANY:
        return True
    for lit in literal_values:
        if isinstance(lit, bool) or isinstance(value, bool):
            if isinstance(lit, bool) and isinstance(value, bool) and lit == value:
                return True
        elif isinstance(lit, float) and isinstance(value, (int, float)):
            if float(value) == lit:
                return True
        elif lit == value:
            return True
    return False


@dataclass(frozen=True)
class OptionRow:
    item: SpecItem
    in_force: tuple  # ((key or "controllers.*.key", value text), ...), grouped
    relation: str  # LITERAL, DIFFERS, SILENT or UNKNOWN


def _group(entries: list) -> tuple:
    """Merges per-controller keys with one value: controllers.*.error_term = x (a, b)."""
    out, groups = [], {}
    for key, value in entries:
        m = re.fullmatch(r"controllers\.([^.]+)\.(.+)", key)
        if m:
            groups.setdefault((m.group(2), value_text(value)), []).append(m.group(1))
        else:
            out.append((key, value_text(value)))
    for (rest, text), names in groups.items():
        if len(names) == 1:
            out.append((f"controllers.{names[0]}.{rest}", text))
        else:
            out.append((f"controllers.*.{rest}", f"{text} ({', '.join(names)})"))
    return tuple(out)


def classify(options) -> tuple:
    """(one OptionRow per §13 item, [(key, value text)] of options that belong to no item)."""
    if not isinstance(options, dict):
        options = {}
    owned = {item.number: [] for item in SPEC13}
    unmatched = []
    for key in options:  # manifest order: model-wide first, then per controller
        for item in SPEC13:
            if item.owns(key):
                owned[item.number].append((key, options[key]))
                break
        else:
            unmatched.append((key, value_text(options[key])))
    rows = []
    for item in SPEC13:
        entries = owned[item.number]
        if not entries:
            relation = UNKNOWN
        elif not all(_is_literal(v, item.literal_values(k)) for k, v in entries):
            relation = DIFFERS
        else:
            relation = SILENT if item.silent else LITERAL
        rows.append(OptionRow(item, _group(entries), relation))
    return rows, unmatched
