"""quadsmc.run: the CLI's flights, bit for bit (CSV logs, metrics.json)."""

import csv
import json

import numpy as np
import pytest

import quadsmc
from conftest import PAPER, SHORT, run_cli


def bits(a: np.ndarray) -> np.ndarray:
    return np.ascontiguousarray(a, dtype=np.float64).view(np.uint64)


@pytest.fixture(scope="module")
def cli_run(cli, tmp_path_factory):
    out = tmp_path_factory.mktemp("cli-run")
    args = ["run", str(PAPER), "--no-plot", "--out", str(out)]
    for k, v in SHORT.items():
        args += ["--set", f"{k}={v}"]
    run_cli(cli, *args)
    return out


def test_logs_are_bit_identical_to_the_cli_csv(paper_short, cli_run):
    results = quadsmc.run(paper_short)
    assert [r.name for r in results] == ["csmc", "sosmc", "asosmc"]
    for r in results:
        with open(cli_run / f"{r.name}.csv", newline="") as f:
            rows = list(csv.reader(f))
        header, body = rows[0], rows[1:]
        assert r.columns == header
        assert r.data.shape == (len(header), len(body))
        for i, name in enumerate(header):
            # The CSV holds shortest round-trip text: float() gives back the exact double.
            expected = np.array([float(row[i]) for row in body])
            assert np.array_equal(bits(r.log[name]), bits(expected)), name


def test_metrics_are_the_cli_metrics_json(paper_short, cli_run):
    results = quadsmc.run(paper_short)
    with open(cli_run / "metrics.json") as f:
        runs = json.load(f)["runs"]
    assert [r.metrics for r in results] == runs
    asosmc = results[2]
    assert asosmc.status == "completed" and asosmc.completed
    assert asosmc.divergence_time is None and asosmc.divergence_reason is None


def test_controllers_by_name_keep_the_given_order(paper_short):
    all_runs = {r.name: r for r in quadsmc.run(paper_short)}
    picked = quadsmc.run(paper_short, ["asosmc", "sosmc"])
    assert [r.name for r in picked] == ["asosmc", "sosmc"]
    for r in picked:
        assert np.array_equal(bits(r.data), bits(all_runs[r.name].data))


def test_a_diverged_flight_is_a_result():
    # CSMC leaves the position bound at 48.02 s on the paper's flight (README).
    s = quadsmc.Scenario.load(str(PAPER)).set("limits.max_position", 3.0)
    (r,) = quadsmc.run(s, ["csmc"])
    assert r.status == "diverged" and not r.completed
    assert r.divergence_reason == "position_limit"
    assert r.divergence_time == r.end_time < s.duration
    assert r.log["t"][-1] <= r.end_time
    assert np.max(np.abs(r.log["x"])) <= 3.0


def test_bad_controllers_are_refused(paper_short):
    with pytest.raises(ValueError, match="no controller named 'pid'.*csmc, sosmc, asosmc"):
        quadsmc.run(paper_short, ["pid"])
    with pytest.raises(TypeError):
        quadsmc.run(paper_short, "asosmc")  # a name, not a list of names
    with pytest.raises(TypeError):
        quadsmc.run(paper_short, [42])
    with pytest.raises(TypeError):
        quadsmc.run("not a scenario object".encode())


def test_the_log_is_read_only_views_of_the_flight_rows(paper_short):
    (r,) = quadsmc.run(paper_short, ["asosmc"])
    # Views of one block (the C++ rows, kept alive by one owner), not per-column copies.
    owners = {id(r.log[c].base) for c in r.columns}
    assert len(owners) == 1 and r.log["t"].base is not None
    assert all(r.log[c].strides == r.log["t"].strides for c in r.columns)
    with pytest.raises(ValueError):
        r.log["x"][0] = 1.0


def test_to_pandas(paper_short):
    pd = pytest.importorskip("pandas")
    (r,) = quadsmc.run(paper_short, ["asosmc"])
    df = r.to_pandas()
    assert list(df.columns) == r.columns
    assert isinstance(df, pd.DataFrame) and len(df) == r.data.shape[1]
