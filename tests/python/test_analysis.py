"""quadsmc.sweep and quadsmc.stability: the data of summary.json and `stability --json`."""

import json
import signal
import threading
import time

import pytest

import quadsmc
from conftest import PAPER, ROOT, run_cli

ROBUSTNESS = ROOT / "scenarios" / "paper-robustness.toml"
# Short flights, a few samples, the metrics a 5 s flight has.
SWEEP_SET = {"sweep.samples": 6, "simulation.duration": 5.0,
             "sweep.compare": ["whole.x.rmse", "whole.z.rmse"]}


def cli_sets(values):
    args = []
    for k, v in values.items():
        args += ["--set", f"{k}={json.dumps(v) if isinstance(v, list) else v}"]
    return args


def test_sweep_summary_is_the_cli_summary_json(cli, tmp_path):
    run_cli(cli, "sweep", str(ROBUSTNESS), "--out", str(tmp_path / "cli"), "--threads", "2",
            "--no-plot", *cli_sets(SWEEP_SET))
    expected = json.loads((tmp_path / "cli" / "summary.json").read_text())
    s = quadsmc.Scenario.load(str(ROBUSTNESS)).update(SWEEP_SET)
    assert quadsmc.sweep(s, threads=2) == expected
    # With a folder of its own: the CLI's files, the same bytes.
    assert quadsmc.sweep(s, out=str(tmp_path / "py"), threads=1) == expected
    for name in ("summary.json", "samples.csv"):
        assert (tmp_path / "py" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()


def test_every_lanes_value_gives_the_same_sweep(tmp_path):
    s = quadsmc.Scenario.load(str(ROBUSTNESS)).update(SWEEP_SET)
    alone = quadsmc.sweep(s, out=str(tmp_path / "1"), threads=1, lanes=1)
    for lanes in (2, 4, 8, "auto"):
        assert quadsmc.sweep(s, out=str(tmp_path / str(lanes)), threads=1, lanes=lanes) == alone
        for name in ("summary.json", "samples.csv"):
            assert ((tmp_path / str(lanes) / name).read_bytes() ==
                    (tmp_path / "1" / name).read_bytes()), (lanes, name)
    for bad in (0, 3, 16, "4", True, None):
        with pytest.raises(ValueError, match="lanes"):
            quadsmc.sweep(s, lanes=bad)
        with pytest.raises(ValueError, match="lanes"):
            quadsmc.tune(s, lanes=bad)


def test_sweep_progress_and_bad_arguments():
    s = quadsmc.Scenario.load(str(ROBUSTNESS)).update(SWEEP_SET)
    seen = []
    quadsmc.sweep(s, threads=1, progress=lambda done, total: seen.append((done, total)))
    assert seen and seen[-1] == (6, 6)
    with pytest.raises(ValueError, match="threads"):
        quadsmc.sweep(s, threads=-1)
    with pytest.raises(TypeError):
        quadsmc.sweep(s, progress=3)
    with pytest.raises(ValueError):
        quadsmc.sweep(s, shard="3/2")
    with pytest.raises(quadsmc.ScenarioError):  # no [sweep] table
        quadsmc.sweep(quadsmc.Scenario.load(str(PAPER)))


def test_ctrl_c_interrupts_a_sweep_and_the_journal_resumes_it(tmp_path):
    many = dict(SWEEP_SET, **{"sweep.samples": 100000})
    s = quadsmc.Scenario.load(str(ROBUSTNESS)).update(many)
    out = tmp_path / "sweep"
    # 1.5 s: time for a worker's first batch (a lane batch of samples per controller) even on a
    # loaded machine, so that the journal holds samples when the interrupt comes.
    timer = threading.Timer(1.5, lambda: signal.pthread_kill(threading.main_thread().ident,
                                                              signal.SIGINT))
    timer.start()
    t0 = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        quadsmc.sweep(s, out=str(out), threads=2)
    # Well before the 100000 samples (~10 min): within a poll and the flights under way.
    assert time.monotonic() - t0 < 30
    timer.join()
    assert (out / "journal.csv").exists() and not (out / "summary.json").exists()
    # The samples finished before the interrupt are journaled (a rerun with `out` resumes them).
    assert len((out / "journal.csv").read_text().splitlines()) > 2  # identity, header, samples


def test_an_exception_in_the_progress_callback_stops_the_sweep(tmp_path):
    many = dict(SWEEP_SET, **{"sweep.samples": 100000})
    s = quadsmc.Scenario.load(str(ROBUSTNESS)).update(many)

    def stop(done, total):
        raise RuntimeError(f"stop at {done}/{total}")

    with pytest.raises(RuntimeError, match="stop at"):
        quadsmc.sweep(s, out=str(tmp_path), threads=2, progress=stop)
    assert not (tmp_path / "summary.json").exists()


def test_stability_is_the_cli_json(cli, tmp_path):
    one = (PAPER.read_text().split("[[controllers]]")[0] +
           '[[controllers]]\nname = "sosmc"\npreset = "sosmc"\n')
    s = quadsmc.Scenario.from_text(one, "sosmc.toml").set("simulation.duration", 5.0)
    got = quadsmc.stability(s, closed_loop=False, horizon=5.0)
    f = tmp_path / "sosmc.toml"
    f.write_text(s.check())
    expected = json.loads(run_cli(cli, "stability", str(f), "--json", "--no-closed-loop",
                                  "--horizon", "5").stdout)
    assert got == expected
    with pytest.raises(ValueError, match="reduced_form"):
        quadsmc.stability(s, reduced_form="literal")
    with pytest.raises(quadsmc.ScenarioError):
        quadsmc.stability(s, horizon=-1.0)


def test_tune_is_the_cli_tune_json(cli, tmp_path):
    """quadsmc.tune returns the tune.json the CLI writes for the same file and --set keys, and
    its tuned cost is never worse than the start's."""
    fair = ROOT / "scenarios" / "tune-fair.toml"
    sets = {"tune.controller": "sosmc", "tune.budget": 20, "simulation.duration": 32.0}
    s = quadsmc.Scenario.load(fair)
    for k, v in sets.items():
        s = s.set(k, v)
    got = quadsmc.tune(s, out=str(tmp_path / "py"), threads=1)
    run_cli(cli, "tune", str(fair), "--out", str(tmp_path / "cli"), "--threads", "2",
            *cli_sets({k: (f'"{v}"' if isinstance(v, str) else v) for k, v in sets.items()}))
    assert got == json.loads((tmp_path / "cli" / "tune.json").read_text())
    (c,) = got["controllers"]
    assert c["name"] == "sosmc" and c["evaluations"] == 20
    assert c["best"]["cost"] <= c["start"]["cost"]
    with pytest.raises(ValueError, match="threads"):
        quadsmc.tune(s, threads=-1)
