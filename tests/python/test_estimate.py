"""estimate(): the numbers of `iceload estimate`'s estimate.csv, bit for bit."""

import threading
import time

import numpy as np
import pytest

import iceload
from helpers import assert_tables_equal, parse_csv_text, run_cli

OPTIONS = "[aided]\nload_bandwidth_hz = 0.5\n[attitude]\nsigma_roll_pitch_meas_deg = 0.5\n"


@pytest.mark.parametrize("pipeline,smooth", [("paper", False), ("aided", False), ("aided", True)])
def test_equal_to_the_command(example_run, tmp_path, pipeline, smooth):
    cli_csv = tmp_path / "cli.csv"
    smooth_flag = ["--smooth"] if smooth else []
    run_cli("estimate", example_run, "-q", "--pipeline", pipeline, *smooth_flag, "-o", cli_csv)
    events = []
    est = iceload.estimate(example_run, pipeline=pipeline, smooth=smooth, events=events)
    assert_tables_equal(est, parse_csv_text(cli_csv))
    assert_tables_equal(est, iceload.read_csv(cli_csv))
    assert "ice_X" in est and ("ice_sigma_X" in est) == (pipeline == "aided")
    assert all(isinstance(t, float) and isinstance(m, str) for t, m in events)
    # output=: the same file, byte for byte
    out = tmp_path / "py.csv"
    iceload.estimate(example_run, pipeline=pipeline, smooth=smooth, output=out)
    assert out.read_bytes() == cli_csv.read_bytes()
    assert not (example_run / "estimate.csv").exists()  # nothing written into the run


def test_options_as_a_file_or_as_text(example_run, tmp_path):
    options = tmp_path / "options.toml"
    options.write_text(OPTIONS)
    cli_csv = tmp_path / "cli.csv"
    run_cli("estimate", example_run, "-q", "--pipeline", "aided", "--options", options,
            "-o", cli_csv)
    expected = iceload.read_csv(cli_csv)
    assert_tables_equal(iceload.estimate(example_run, "aided", options=options), expected)
    assert_tables_equal(iceload.estimate(example_run, "aided", options=str(options)), expected)
    assert_tables_equal(iceload.estimate(example_run, "aided", options=OPTIONS), expected)
    default = iceload.estimate(example_run, "aided")
    assert not np.array_equal(default["ice_X"], expected["ice_X"])  # the options were used


def test_a_dataframe_with_pandas(example_run):
    pandas = pytest.importorskip("pandas")
    df = iceload.estimate(example_run, "paper", pandas=True)
    assert isinstance(df, pandas.DataFrame) and df.columns[0] == "t"


def test_the_interpreter_runs_on_while_it_estimates(example_run):
    # The GIL is released: this thread's loop goes on at its pace while another estimates.
    done = threading.Event()
    took = []

    def work():
        start = time.perf_counter()
        iceload.estimate(example_run, "aided", smooth=True)
        took.append(time.perf_counter() - start)
        done.set()

    worker = threading.Thread(target=work)
    last, blocked = time.perf_counter(), 0.0  # s of this loop's gaps over 20 ms, from the start
    worker.start()
    while not done.is_set():
        now = time.perf_counter()
        if now - last > 0.02:
            blocked += now - last
        last = now
    worker.join()
    assert blocked < 0.5 * took[0], (blocked, took[0])  # held, it would be all of it
