"""Shared fixtures: the repository's scenarios, and the `waylay` binary the tests compare with
(the test command's build, made here if missing)."""

import pathlib
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[3]


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def cli():
    """The command line, as `cargo test` builds it: after the test command this is fresh at once,
    where `cargo build -p waylay-cli` would resolve other features and rebuild half the
    workspace (3.8 min of the suite's 4.5 in a run here)."""
    subprocess.run(["cargo", "test", "-q", "--workspace", "--no-run"], cwd=ROOT, check=True)
    return ROOT / "target" / "debug" / "waylay"


@pytest.fixture(scope="session")
def paper():
    import waylay

    return waylay.load(ROOT / "scenarios" / "paper-circle.toml")


@pytest.fixture(scope="session")
def small_sweep():
    """The paper's sweep at 24 cases, as a scenario file the command line also reads."""
    import waylay

    s = waylay.load(ROOT / "scenarios" / "sweep-paper-circle.toml")
    return s.with_values({"sweep.cases": 24})
