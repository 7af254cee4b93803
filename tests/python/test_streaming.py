"""The streaming Estimator: a run's rows fed in the offline merge order give exactly the causal
rows of `iceload estimate`."""

import numpy as np
import pytest

import iceload
from helpers import assert_tables_equal, run_cli, stream


def check_stream(run_dir, tmp_path, pipeline):
    cli_csv = tmp_path / f"{pipeline}.csv"
    run_cli("estimate", run_dir, "-q", "--pipeline", pipeline, "-o", cli_csv)
    expected = iceload.read_csv(cli_csv)
    estimator = iceload.Estimator(run_dir / "vessel.toml", pipeline=pipeline)
    assert estimator.pipeline == pipeline
    assert estimator.columns == list(expected)
    run = iceload.read_run(run_dir)
    assert estimator.imu_count == len(run.imus)
    rows, initialising = stream(run, estimator)
    assert_tables_equal(rows, expected)
    assert initialising > 0 and initialising + len(rows["t"]) == len(run["imu1"]["t"])
    assert isinstance(estimator.finish(), list)


@pytest.mark.parametrize("pipeline", ["paper", "aided"])
def test_equal_to_the_command_causal(example_run, tmp_path, pipeline):
    check_stream(example_run, tmp_path, pipeline)


def test_with_a_speed_log_and_gnss_quality(speed_log_run, tmp_path):
    check_stream(speed_log_run, tmp_path, "aided")


def test_imu_arrays_are_checked(example_run):
    estimator = iceload.Estimator(example_run / "vessel.toml", "paper")
    with pytest.raises(ValueError, match=r"f must have shape \(4, 3\)"):
        estimator.imu(0.0, np.zeros((3, 3)), np.zeros((4, 3)))
    with pytest.raises(ValueError, match="valid must have 4 entries"):
        estimator.imu(0.0, np.zeros((4, 3)), np.zeros((4, 3)), valid=[True])
    assert estimator.imu(0.0, np.zeros((4, 3)), np.zeros((4, 3)), valid=[True] * 4) is None


def test_a_utc_column_when_told_the_utc_start(example_run):
    estimator = iceload.Estimator(example_run / "vessel.toml", "aided", utc_start=1.5e9)
    assert estimator.columns[:2] == ["t", "utc"]
