"""ClosedLoop stepping, reset, and Python controllers flying the registered plants."""

import math
import signal
import sys
import threading
import time
import tomllib

import numpy as np
import pytest

import quadsmc
from conftest import PAPER, ROOT

sys.path.insert(0, str(ROOT / "examples" / "python"))
from pd_controller import PD  # noqa: E402  (the example is what the tests fly)


def bits(a):
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


def same_flight(a: quadsmc.Result, b: quadsmc.Result) -> bool:
    return a.columns == b.columns and np.array_equal(bits(a.data), bits(b.data)) and \
        a.metrics["windows"] == b.metrics["windows"]


def test_stepping_to_the_end_is_the_run(paper_short):
    loop = quadsmc.ClosedLoop(paper_short, "asosmc")
    assert loop.time == 0.0 and not loop.finished
    calls = 1
    while loop.step():  # False from the call that reaches the end
        calls += 1
    assert calls == round(paper_short.duration / 0.005)
    assert loop.finished and loop.time == pytest.approx(paper_short.duration)
    (expected,) = quadsmc.run(paper_short, ["asosmc"])
    assert same_flight(loop.finish(), expected)


def test_run_until_stops_at_the_first_sample_at_or_after_t(paper_short):
    loop = quadsmc.ClosedLoop(paper_short, "sosmc")
    assert loop.run_until(1.2345)
    assert 1.2345 <= loop.time < 1.2345 + 0.005 + 1e-12
    assert loop.last_row["t"] == loop.time
    assert np.array_equal(loop.measurement.position,
                          [loop.last_row["x"], loop.last_row["y"], loop.last_row["z"]])
    assert not loop.run_until(1e9)  # flies to the end


def test_reset_is_a_fresh_flight_bit_for_bit(paper_short):
    loop = quadsmc.ClosedLoop(paper_short, "asosmc")
    loop.run_until(2.0)
    loop.reset()
    assert loop.time == 0.0
    (fresh,) = quadsmc.run(paper_short, ["asosmc"])
    assert same_flight(loop.finish(), fresh)


def test_reset_to_an_initial_state_is_that_scenario(paper_short):
    initial = {"position": [0.5, -0.25, 0.1], "euler": [0.05, 0.0, -0.1]}
    loop = quadsmc.ClosedLoop(paper_short, "sosmc")
    loop.run_until(1.0)
    loop.reset(initial)
    assert np.array_equal(loop.state[:3], initial["position"])
    moved = paper_short.copy().update({"initial.position": initial["position"],
                                       "initial.euler": initial["euler"]})
    (expected,) = quadsmc.run(moved, ["sosmc"])
    assert same_flight(loop.finish(), expected)


def test_bad_reset_and_run_until_arguments(paper_short):
    loop = quadsmc.ClosedLoop(paper_short, "asosmc")
    with pytest.raises(ValueError, match="finite"):
        loop.run_until(math.nan)
    with pytest.raises(KeyError, match="positon"):
        loop.reset({"positon": [0, 0, 0]})
    with pytest.raises(ValueError, match="expected 3"):
        loop.reset({"position": [0, 0]})
    with pytest.raises(quadsmc.ScenarioError) as info:
        loop.reset({"position": [math.nan, 0, 0]})
    assert info.value.key == "initial.position[0]"
    with pytest.raises(quadsmc.ScenarioError) as info:  # the paper's model has no rotor state
        loop.reset({"rotor_speeds": [100, 100, 100, 100]})
    assert info.value.key == "initial.rotor_speeds"
    with pytest.raises(TypeError):
        loop.reset([0, 0, 0])
    with pytest.raises(TypeError):
        loop.reset({"position": "abc"})
    with pytest.raises(ValueError, match="no controller named"):
        quadsmc.ClosedLoop(paper_short, "nope")
    with pytest.raises(TypeError):
        quadsmc.ClosedLoop(paper_short, 3.0)


HOVER = """name = "hover"
[reference]
kind = "hover"
position = [0.5, -0.5, 1.0]
[disturbance]
preset = "none"
[simulation]
duration = 8.0
[plant]
model = "{plant}"
[[controllers]]
name = "asosmc"
preset = "asosmc"
"""


def hover_scenario(plant_model: str = "euler-rate") -> quadsmc.Scenario:
    return quadsmc.Scenario.from_text(HOVER.format(plant=plant_model), "hover.toml")


@pytest.mark.parametrize("plant", ["euler-rate", "rigid-body"])
def test_a_python_pd_holds_hover_on_every_plant(plant):
    s = hover_scenario(plant)
    (r,) = quadsmc.run(s, [PD.for_scenario(s)])
    assert r.completed and r.law == "python" and r.name == "python-pd"
    settled = r.log["t"] >= 6.0
    for axis, target in zip("xyz", [0.5, -0.5, 1.0]):
        # The PD's envelope exp(-zeta wn t) = exp(-9.6) ~ 7e-5 of the 1 m offset at 6 s (measured
        # 5e-5 m): 1 mm leaves a factor of ten and still fails a PD that does not converge.
        assert np.max(np.abs(r.log[axis][settled] - target)) < 1e-3, axis


def test_a_python_pd_tracks_the_paper_trajectory(paper_short):
    (r,) = quadsmc.run(paper_short, [PD.for_scenario(paper_short)])
    after_step = r.log["t"] >= 3.0
    # The reference's acceleration is fed forward, so what remains of the horizontal error is the
    # drag and the small-angle tilt inversion: measured 0.052 m; bound 0.1 m (5 % of the radius).
    err = np.hypot(r.log["e_x"][after_step], r.log["e_y"][after_step])
    assert r.completed and np.max(err) < 0.1


def test_a_python_open_loop_is_the_cpp_open_loop_bit_for_bit():
    text = (PAPER.read_text() + '\n[[controllers]]\nname = "hold"\nkind = "open-loop"\n')
    s = quadsmc.Scenario.from_text(text, "open-loop.toml").update(
        {"simulation.duration": 2.0, "disturbance.preset": "none"})
    v = tomllib.loads(s.check())["vehicle"]
    thrust = 1.0 * v["mass"] * v["gravity"]  # OpenLoopConfig: thrust_to_weight m g

    def hold(measurement, reference):
        return (thrust, 0.0, 0.0, 0.0)

    (cpp,) = quadsmc.run(s, ["hold"])
    (py,) = quadsmc.run(s, [hold])
    assert py.name == "hold" and same_flight(py, cpp)


def test_rotor_speeds_go_through_the_mixer():
    s = hover_scenario().set("simulation.duration", 1.0)
    v = tomllib.loads(s.check())["vehicle"]
    # Equal speeds give u1 = 4 k w^2 and no torque: the speed whose thrust is the weight hovers.
    w = math.sqrt(v["mass"] * v["gravity"] / (4 * v["thrust_coefficient"]))
    ctl = quadsmc.PythonController(lambda m, r: [w] * 4, name="spin", output="rotor_speeds")
    (r,) = quadsmc.run(s, [ctl])
    assert np.allclose(r.log["u1"], v["mass"] * v["gravity"], rtol=1e-12)
    assert np.allclose(r.log["w1"], w, rtol=1e-12)
    assert np.max(np.abs(r.log["z"])) < 1e-9  # the vehicle, at rest, stays at rest


def test_python_controller_errors_propagate(paper_short):
    def broken(m, r):
        return 1 / 0

    with pytest.raises(ZeroDivisionError):
        quadsmc.run(paper_short, [broken])
    with pytest.raises(ValueError, match="expected 4 numbers"):
        quadsmc.run(paper_short, [lambda m, r: (1.0, 2.0)])
    with pytest.raises(ValueError, match="expected 4 numbers"):
        quadsmc.run(paper_short, [lambda m, r: ("a", 0, 0, 0)])
    with pytest.raises(ValueError, match="output"):
        quadsmc.PythonController(lambda m, r: None, output="torques")
    # A nan command is a numerical event of the flight, not an exception: it diverges.
    (r,) = quadsmc.run(paper_short, [lambda m, r: (math.nan, 0.0, 0.0, 0.0)])
    assert r.status == "diverged" and r.divergence_reason == "non_finite_state"


def test_a_loop_whose_controller_raised_needs_a_reset(paper_short):
    calls = [0]

    def flaky(m, r):
        calls[0] += 1
        if calls[0] == 10:
            raise ArithmeticError("once")
        return (0.6, 0.0, 0.0, 0.0)

    loop = quadsmc.ClosedLoop(paper_short, flaky)
    with pytest.raises(ArithmeticError):
        loop.run_until(1.0)
    with pytest.raises(RuntimeError, match="reset"):
        loop.step()
    loop.reset()
    assert loop.run_until(0.5) and loop.time >= 0.5


def test_controller_reset_hook_and_memory(paper_short):
    calls = []
    ctl = quadsmc.PythonController(lambda m, r: (0.6, 0, 0, 0), name="c",
                                   reset=lambda: calls.append(1))
    loop = quadsmc.ClosedLoop(paper_short, ctl)
    loop.reset()
    assert len(calls) == 2  # at construction and at reset


def test_ctrl_c_stops_a_python_controller_flight():
    # 12,000 samples of at least 1 ms each: 12 s unless the interrupt stops it.
    def slow(m, r):
        time.sleep(0.001)
        return (0.6, 0.0, 0.0, 0.0)

    timer = threading.Timer(0.3, lambda: signal.pthread_kill(threading.main_thread().ident,
                                                              signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        quadsmc.run(quadsmc.Scenario.load(str(PAPER)), [slow])
    timer.join()
    assert time.monotonic() - t0 < 6.0
