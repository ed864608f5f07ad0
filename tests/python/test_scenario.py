"""Scenario.load / from_text / set / check: the CLI's pipeline and its error attributes."""

import math

import pytest

import quadsmc
from conftest import PAPER, run_cli

BAD_MASS = """name = "bad"
[vehicle]
preset = "paper"
mass = -1.0
"""


def test_check_is_the_cli_effective_scenario(cli):
    s = quadsmc.Scenario.load(str(PAPER))
    assert s.check() == run_cli(cli, "check", str(PAPER)).stdout


def test_set_is_the_cli_set(cli):
    s = quadsmc.Scenario.load(str(PAPER))
    s.set("simulation.duration", 5.0).set("simulation.integrator", "rk4")
    s.set("controllers.asosmc.beta[2]", 3.5)
    expected = run_cli(cli, "check", str(PAPER), "--set", "simulation.duration=5.0",
                       "--set", "simulation.integrator=rk4",
                       "--set", "controllers.asosmc.beta[2]=3.5").stdout
    assert s.check() == expected
    assert s.overrides == ["simulation.duration=5.0", "simulation.integrator=rk4",
                           "controllers.asosmc.beta[2]=3.5"]


def test_load_takes_a_path_object():
    assert quadsmc.Scenario.load(PAPER).check() == quadsmc.Scenario.load(str(PAPER)).check()


def test_from_text_round_trips_the_effective_scenario():
    s = quadsmc.Scenario.load(str(PAPER))
    again = quadsmc.Scenario.from_text(s.check(), "effective.toml")
    assert again.check() == s.check()
    assert again.controllers == ["csmc", "sosmc", "asosmc"]


def test_error_attributes_name_file_line_key_value_and_range():
    with pytest.raises(quadsmc.ScenarioError) as info:
        quadsmc.Scenario.from_text(BAD_MASS, "bad.toml")
    e = info.value
    assert isinstance(e, ValueError)
    assert (e.file, e.line, e.key, e.value) == ("bad.toml", 4, "vehicle.mass", "-1")
    assert e.column == 8
    assert e.range is not None and "0" in e.range
    assert "vehicle.mass" in str(e)


def test_unknown_key_is_refused_with_its_name(paper_short):
    before = paper_short.check()
    with pytest.raises(quadsmc.ScenarioError) as info:
        paper_short.set("vehicle.mas", 0.07)
    assert info.value.key == "vehicle.mas"
    assert paper_short.check() == before  # a failed set changes nothing


def test_nan_is_refused_by_the_range_check(paper_short):
    with pytest.raises(quadsmc.ScenarioError) as info:
        paper_short.set("vehicle.mass", math.nan)
    assert info.value.key == "vehicle.mass"
    assert info.value.value == "nan"


def test_missing_file():
    with pytest.raises(quadsmc.ScenarioError) as info:
        quadsmc.Scenario.load("/nonexistent/scenario.toml")
    assert info.value.file == "/nonexistent/scenario.toml"
    assert info.value.line is None and info.value.key is None


def test_wrong_value_types_raise_type_error(paper_short):
    with pytest.raises(TypeError):
        paper_short.set("vehicle.mass", {"a": 1})
    with pytest.raises(TypeError):
        paper_short.set("vehicle.mass", None)
    with pytest.raises(TypeError):
        paper_short.set(3, 1.0)
    with pytest.raises(TypeError):
        quadsmc.Scenario.load(42)


def test_update_validates_keys_together(paper_short):
    # step = 0.003 does not divide 5 s, 6 s with step 0.003 does: only together are they valid.
    with pytest.raises(quadsmc.ScenarioError):
        paper_short.copy().set("simulation.step", 0.003)
    s = paper_short.copy().update({"simulation.step": 0.003, "simulation.control_period": 0.003,
                                   "simulation.duration": 6.0})
    assert s.step == 0.003 and s.duration == 6.0
