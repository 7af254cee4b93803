"""estimate(): the numbers of `iceload estimate`'s estimate.csv, bit for bit."""

import datetime
import math
import shutil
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


@pytest.mark.parametrize("pipeline,smooth", [("paper", False), ("aided", True)])
def test_the_binary_table_is_numpys_and_the_csvs_numbers(example_run, tmp_path, pipeline, smooth):
    # `-o estimate.npy`: numpy.load reads it as a structured array, mapped or not; the fields are
    # the CSV's columns with the very same doubles; estimate(output=...npy) reads it back.
    smooth_flag = ["--smooth"] if smooth else []
    cli_csv, cli_npy = tmp_path / "cli.csv", tmp_path / "cli.npy"
    run_cli("estimate", example_run, "-q", "--pipeline", pipeline, *smooth_flag, "-o", cli_csv)
    run_cli("estimate", example_run, "-q", "--pipeline", pipeline, *smooth_flag, "-o", cli_npy)
    table = np.load(cli_npy)
    mapped = np.load(cli_npy, mmap_mode="r")
    expected = parse_csv_text(cli_csv)
    assert list(table.dtype.names) == list(expected)
    assert_tables_equal({n: table[n] for n in table.dtype.names}, expected)
    assert_tables_equal({n: np.asarray(mapped[n]) for n in mapped.dtype.names}, expected)
    py_npy = tmp_path / "py.npy"
    est = iceload.estimate(example_run, pipeline=pipeline, smooth=smooth, output=py_npy)
    assert py_npy.read_bytes() == cli_npy.read_bytes()
    assert_tables_equal(est, expected)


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


UTC0 = 1440072000.123  # Unix s of the example run's t = 0, for the chained parts
SPLITS = (0.0, 20.5, 41.37)  # s: where each part starts


def _write_utc_start(run_dir, unix):
    iso = datetime.datetime.fromtimestamp(round(unix, 3), datetime.timezone.utc)
    (run_dir / "sensors/utc_start.txt").write_text(
        f"unix {unix:.6f}\niso {iso.strftime('%Y-%m-%dT%H:%M:%S.%f')[:-3]}Z\n")


def _split(run, base, rebase):
    """run's sensor files in three run directories part1..part3 at SPLITS: with rebase, each
    part's t from 0 and its own utc_start.txt (the whole's + its start); else as written."""
    parts = []
    for k, start in enumerate(SPLITS):
        end = SPLITS[k + 1] if k + 1 < len(SPLITS) else math.inf
        part = base / f"part{k + 1}"
        (part / "sensors").mkdir(parents=True)
        shutil.copy(run / "vessel.toml", part / "vessel.toml")
        for csv in (run / "sensors").glob("*.csv"):
            out = []
            for line in csv.read_text().splitlines():
                t_text, _, rest = line.partition(",")
                try:
                    t = float(t_text)
                except ValueError:  # the header
                    out.append(line)
                    continue
                if (k == 0 or t >= start) and t < end:
                    out.append(f"{t - start!r},{rest}" if rebase else line)
            (part / "sensors" / csv.name).write_text("\n".join(out) + "\n")
        if rebase:
            _write_utc_start(part, UTC0 + start)
        parts.append(part)
    return parts


@pytest.mark.parametrize("pipeline,smooth", [("paper", False), ("aided", False), ("aided", True)])
def test_a_list_of_run_directories_is_one_log(example_run, tmp_path, pipeline, smooth):
    # Re-based parts with their own UTC starts: the whole run's estimate, bit for bit (the
    # shift is exact, tests/estimator/test_chain.cpp), and the command's with the same list.
    _write_utc_start(example_run, UTC0)
    parts = _split(example_run, tmp_path, rebase=True)
    whole = iceload.estimate(example_run, pipeline=pipeline, smooth=smooth)
    chain = iceload.estimate(parts, pipeline=pipeline, smooth=smooth)
    assert "utc" in chain
    assert_tables_equal(chain, whole)
    cli_csv = tmp_path / "cli.csv"
    smooth_flag = ["--smooth"] if smooth else []
    run_cli("estimate", *parts, "-q", "--pipeline", pipeline, *smooth_flag, "-o", cli_csv)
    assert_tables_equal(chain, iceload.read_csv(cli_csv))
    assert not (parts[0] / "estimate.csv").exists()
    # One directory in a list is that directory.
    assert_tables_equal(iceload.estimate([example_run], pipeline=pipeline, smooth=smooth), whole)


def test_a_list_without_utc_start_takes_the_times_as_written(example_run, tmp_path):
    parts = _split(example_run, tmp_path, rebase=False)
    assert_tables_equal(iceload.estimate(parts, "aided"), iceload.estimate(example_run, "aided"))
    # Re-based without UTC starts, the parts overlap: refused, naming both files.
    rebased = _split(example_run, tmp_path / "rebased", rebase=True)
    for part in rebased:
        (part / "sensors/utc_start.txt").unlink()
    with pytest.raises(iceload.InputError, match=r"part2/sensors/\w+\.csv:2: .* is not after"):
        iceload.estimate(rebased, "aided")
    # A UTC start in some only: refused, naming the one without.
    _write_utc_start(rebased[0], UTC0)
    with pytest.raises(iceload.InputError, match=r"part2: no sensors/utc_start.txt, but"):
        iceload.estimate(rebased, "aided")
