"""Setup shared by the plot tests that run the real `quadsmc` CLI or render a folder twice.

CTest passes QUADSMC_CLI (the built binary) and QUADSMC_SCENARIO (scenarios/paper.toml); without
them the tests that need the CLI are skipped (requires_cli).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile

import plotcheck

HERE = os.path.dirname(os.path.abspath(__file__))
CLI = os.environ.get("QUADSMC_CLI", "")
SCENARIO = os.environ.get("QUADSMC_SCENARIO", "")
SWEEP_SCENARIO = os.path.join(HERE, "data", "sweep.toml")  # 16 samples of 4 s flights


def cli_available() -> bool:
    return bool(CLI) and os.access(CLI, os.X_OK) and os.path.isfile(SCENARIO)


def requires_cli(cls):
    """Skips a TestCase when the quadsmc CLI is not built."""
    import unittest

    return unittest.skipUnless(cli_available(), "QUADSMC_CLI / QUADSMC_SCENARIO not set: the "
                               "quadsmc CLI is not built")(cls)


def run_cli(*args: str, timeout: float = 600, env=None) -> subprocess.CompletedProcess:
    """Runs `quadsmc args...`; returns the CompletedProcess (text output)."""
    return subprocess.run([CLI, *args], capture_output=True, text=True, timeout=timeout, env=env)


def run_cli_ok(*args: str, codes=(0,)) -> subprocess.CompletedProcess:
    """run_cli that raises (failing setUpClass) unless the exit code is one of `codes`."""
    r = run_cli(*args)
    if r.returncode not in codes:
        raise RuntimeError(f"quadsmc {' '.join(args)} failed ({r.returncode}): {r.stderr}")
    return r


class _TemporaryFolder:
    """Mixin: cls.tmp, a folder removed after the TestCase's tests."""

    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.mkdtemp(prefix="quadsmc_plot_")

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.tmp, ignore_errors=True)


class RenderedTwice(_TemporaryFolder):
    """Mixin for unittest.TestCase: an output folder made by make_outdir(path) in cls.a, a copy
    in cls.b, and the plot script run on both (cls.results), with plot_args."""

    plot_args = ()

    @classmethod
    def make_outdir(cls, path: str):
        raise NotImplementedError

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.a = os.path.join(cls.tmp, "a")
        cls.make_outdir(cls.a)
        cls.b = os.path.join(cls.tmp, "b")
        shutil.copytree(cls.a, cls.b)
        cls.results = [plotcheck.run_plot(d, *cls.plot_args) for d in (cls.a, cls.b)]


class SweptOnce(_TemporaryFolder):
    """Mixin for unittest.TestCase: one real `quadsmc sweep SWEEP_SCENARIO sweep_args...` into
    cls.a (cls.sweep: its CompletedProcess)."""

    sweep_args = ()

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.a = os.path.join(cls.tmp, "a")
        cls.sweep = run_cli_ok("sweep", SWEEP_SCENARIO, "--out", cls.a, *cls.sweep_args)
