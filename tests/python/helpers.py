"""What the Python package's tests share: the paths, the iceload command, exact comparison of
tables, a CSV parsed by hand, the short scenario of the testbed's tests.

The environment CTest gives (python/CMakeLists.txt): PYTHONPATH (the package in the build
directory), ICELOAD_CLI (the iceload command), ICELOAD_SOURCE_DIR."""

import math
import os
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

import iceload

SOURCE_DIR = Path(os.environ.get("ICELOAD_SOURCE_DIR", Path(__file__).resolve().parents[2]))
EXAMPLE_RUN = SOURCE_DIR / "scenarios/examples/analytic_transit"
LIBRARY = SOURCE_DIR / "scenarios/library"

needs_simulator = pytest.mark.skipif(not iceload.has_simulator,
                                     reason="built without the simulator")

# 30 s of open water in a current with a speed log: every stream the estimator reads, gnss.csv
# with its fix_quality and hdop columns (the simulator writes both).
SPEED_LOG_SCENARIO = """
[scenario]
name = "python_speed_log"
[run]
duration = 30.0
seed = 7
initial_speed = 6.0
initial_heading = 10.0
[[autopilot.command]]
t = 0.0
speed = 6.0
heading = 10.0
[truth.current]
speed = 0.4
direction_to = 45.0
[sensors]
grade = "mems"
speed_log = true
[estimator]
pipeline = "aided"
calibration = "none"
[score]
skip = 5.0
"""


def cli_path() -> str:
    cli = os.environ.get("ICELOAD_CLI")
    if not cli or not os.access(cli, os.X_OK):
        pytest.skip("ICELOAD_CLI is not set to the iceload command")
    return cli


def run_cli(*args) -> subprocess.CompletedProcess:
    """The iceload command with `args`; its failure fails the test with its stderr."""
    r = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    assert r.returncode == 0, f"iceload {' '.join(map(str, args))}: {r.stderr}"
    return r


def assert_tables_equal(a: dict, b: dict):
    """Same columns in the same order and every value equal bit for bit (NaN equal to NaN)."""
    assert list(a) == list(b)
    for name in a:
        x, y = np.asarray(a[name]), np.asarray(b[name])
        assert x.dtype == np.float64 and y.dtype == np.float64, name
        assert x.shape == y.shape, name
        same = (x == y) | (np.isnan(x) & np.isnan(y))
        assert same.all(), f"{name}: first difference at row {int(np.argmin(same))}"


def parse_csv_text(path: Path) -> dict:
    """A run-directory CSV read by hand: `#` lines skipped, the header, then the numbers as
    Python reads them (float() rounds correctly, as the C++ reader does)."""
    lines = [l for l in path.read_text().splitlines() if l.strip() and not l.startswith("#")]
    names = lines[0].split(",")
    rows = [[float(x) if x else math.nan for x in l.split(",")] for l in lines[1:]]
    return {n: np.array([r[i] for r in rows]) for i, n in enumerate(names)}


# RunLog::play's order of the other streams at one time (estimator/src/run_log.cpp: the last
# stream checked wins a tie): speed log, propulsion, wind, heading, gnss.
TIE_ORDER = {"speed_log": 0, "propulsion": 1, "wind": 2, "heading": 3, "gnss": 4}


def stream(run, estimator) -> dict:
    """Every row of `run` (a read_run) through a streaming iceload.Estimator in the offline
    merge order: the samples of other streams at or before t, oldest first, then the IMU epoch
    at t. Returns the estimates' rows as {column: array} (the epochs that returned None left
    out), with the number of epochs that returned None."""
    samples = []
    for name in TIE_ORDER:
        if name in run:
            samples += [(t, TIE_ORDER[name], name, i) for i, t in enumerate(run[name]["t"])]
    samples.sort()
    gnss = run["gnss"]
    fix_quality = gnss.get("fix_quality", np.full(len(gnss["t"]), -1.0))
    hdop = gnss.get("hdop", np.full(len(gnss["t"]), math.nan))
    feed = {
        "gnss": lambda i: estimator.gnss(gnss["t"][i], gnss["lat"][i], gnss["lon"][i],
                                         gnss["alt"][i], fix_quality[i], hdop[i]),
        "heading": lambda i: estimator.heading(*(run["heading"][c][i] for c in ("t", "heading"))),
        "wind": lambda i: estimator.wind(*(run["wind"][c][i] for c in ("t", "speed", "angle"))),
        "propulsion": lambda i: estimator.propulsion(*(run["propulsion"][c][i] for c in (
            "t", "rpm_port", "rpm_stbd", "pd_port", "pd_stbd", "rudder_port", "rudder_stbd"))),
        "speed_log": lambda i: estimator.speed_log(
            *(run["speed_log"][c][i] for c in ("t", "speed_along", "speed_across"))),
    }
    imus = run.imus
    t_imu = imus[0]["t"]
    for imu in imus:  # the IMUs share one clock in these runs
        assert np.array_equal(imu["t"], t_imu)
    f = np.stack([np.column_stack([imu[c] for c in ("fx", "fy", "fz")]) for imu in imus], axis=1)
    omega = np.stack([np.column_stack([imu[c] for c in ("wx", "wy", "wz")]) for imu in imus],
                     axis=1)
    rows = {c: [] for c in estimator.columns}
    initialising = 0
    next_sample = 0
    for k, t in enumerate(t_imu):
        while next_sample < len(samples) and samples[next_sample][0] <= t:
            _, _, name, i = samples[next_sample]
            feed[name](i)
            next_sample += 1
        row = estimator.imu(t, f[k], omega[k])
        if row is None:
            initialising += 1
            continue
        assert list(row) == estimator.columns
        for c, v in row.items():
            rows[c].append(v)
    return {c: np.array(v, dtype=np.float64) for c, v in rows.items()}, initialising
