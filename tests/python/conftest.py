"""Shared fixtures of the Python module's tests (docs/python.md).

Run by ctest (label `python`) with PYTHONPATH set to the build tree's python/ folder and
QUADSMC_CLI to the CLI built beside it, whose output files the module's results are compared to.
"""

import os
import pathlib
import subprocess

import pytest

import quadsmc

ROOT = pathlib.Path(__file__).resolve().parents[2]
PAPER = ROOT / "scenarios" / "paper.toml"
# A 5 s paper flight: the step at 1 s, no disturbance yet; keeps each flight ~1 ms.
SHORT = {"simulation.duration": 5.0}


@pytest.fixture
def paper_short() -> quadsmc.Scenario:
    return quadsmc.Scenario.load(str(PAPER)).update(SHORT)


@pytest.fixture(scope="session")
def cli() -> str:
    path = os.environ.get("QUADSMC_CLI")
    if not path or not os.path.exists(path):
        pytest.skip("QUADSMC_CLI is not set to the quadsmc binary (ctest sets it)")
    return path


def run_cli(cli_path: str, *args: str, check: bool = True) -> subprocess.CompletedProcess:
    return subprocess.run([cli_path, *args], capture_output=True, text=True, check=check)
