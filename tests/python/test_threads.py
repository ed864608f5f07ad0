"""The GIL is released while C++ flies; flights from several Python threads are the same flights.

The GIL tests do not time anything. The switch interval is made very long, so the thread that
holds the GIL keeps it until it releases it itself; a counting thread that gives the GIL back at
every count (time.sleep(0)) can then count during a call only if that call released the GIL.
"""

import sys
import threading
import time

import numpy as np
import pytest

import quadsmc
from conftest import PAPER, ROOT

ROBUSTNESS = ROOT / "scenarios" / "paper-robustness.toml"


def counts_during(call):
    """How many times another thread counted while `call()` ran (0 when it kept the GIL)."""
    old = sys.getswitchinterval()
    sys.setswitchinterval(100.0)
    counter = [0]
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            counter[0] += 1
            time.sleep(0)  # releases the GIL at every count

    t = threading.Thread(target=spin)
    try:
        t.start()
        while counter[0] == 0:
            time.sleep(0.001)
        before = counter[0]  # from here to the call this thread holds the GIL
        call()
        after = counter[0]
    finally:
        stop.set()
        t.join()
        sys.setswitchinterval(old)
    return after - before


@pytest.fixture
def paper():
    return quadsmc.Scenario.load(str(PAPER))


def test_a_flight_releases_the_gil(paper):
    assert counts_during(lambda: quadsmc._quadsmc._run(paper, ["asosmc"])) > 0


def test_stepping_releases_the_gil(paper):
    loop = quadsmc.ClosedLoop(paper, "asosmc")
    assert counts_during(lambda: loop.run_until(30.0)) > 0


def test_a_sweep_releases_the_gil():
    s = quadsmc.Scenario.load(str(ROBUSTNESS)).update(
        {"sweep.samples": 4, "simulation.duration": 5.0, "sweep.compare": ["whole.x.rmse"]})
    assert counts_during(lambda: quadsmc.sweep(s, threads=1)) > 0


def test_the_counter_sees_a_call_that_keeps_the_gil():
    # The method's own check: a call that holds the GIL throughout lets nothing count.
    def busy():
        t0 = time.perf_counter()
        while time.perf_counter() - t0 < 0.05:
            pass

    assert counts_during(busy) == 0


def test_flights_on_two_threads_are_the_flights_on_one(paper):
    paper.set("simulation.duration", 20.0)
    serial = [quadsmc.run(paper, [name])[0] for name in ("sosmc", "asosmc")]
    out = {}

    def fly(name):
        out[name] = quadsmc.run(paper, [name])[0]

    threads = [threading.Thread(target=fly, args=(n,)) for n in ("sosmc", "asosmc")]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in serial:
        assert np.array_equal(out[r.name].data.view(np.uint64), r.data.view(np.uint64))


def test_one_loop_refuses_a_second_thread_while_it_flies(paper):
    # A Python controller that waits for the other thread: the loop is busy while it waits.
    entered, release = threading.Event(), threading.Event()

    def slow(m, r):
        if m.t > 0.0 and not entered.is_set():
            entered.set()
            release.wait(10)
        return (0.6, 0.0, 0.0, 0.0)

    loop = quadsmc.ClosedLoop(paper, slow)
    t = threading.Thread(target=lambda: loop.run_until(0.1))
    t.start()
    assert entered.wait(10)
    with pytest.raises(RuntimeError, match="in use"):
        loop.step()
    release.set()
    t.join()
    assert loop.time >= 0.1
