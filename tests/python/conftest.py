"""Fixtures of the Python package's tests (one CTest test, label python). Runs are copied or
written into pytest's temporary directories, never into the source tree."""

import shutil
from pathlib import Path

import pytest

import iceload
from helpers import EXAMPLE_RUN, SPEED_LOG_SCENARIO


@pytest.fixture
def example_run(tmp_path) -> Path:
    """A copy of the bundled example run (60 s of an analytic transit, four IMUs)."""
    dst = tmp_path / "analytic_transit"
    shutil.copytree(EXAMPLE_RUN, dst)
    return dst


@pytest.fixture(scope="session")
def speed_log_run(tmp_path_factory) -> Path:
    """SPEED_LOG_SCENARIO simulated once for the session (the run directory, not to be changed)."""
    if not iceload.has_simulator:
        pytest.skip("built without the simulator")
    base = tmp_path_factory.mktemp("speed_log")
    scenario = base / "scenario.toml"
    scenario.write_text(SPEED_LOG_SCENARIO)
    iceload.simulate(scenario, base / "run")
    return base / "run"
