"""read_run: a run directory's tables as the CSV text's numbers, through the project's reader."""

from pathlib import Path

import numpy as np
import pytest

import iceload
from helpers import assert_tables_equal, parse_csv_text, run_cli


def test_streams_are_the_numbers_of_the_csv_text(example_run):
    run = iceload.read_run(example_run)
    assert list(run) == ["imu1", "imu2", "imu3", "imu4", "gnss", "heading", "wind", "propulsion"]
    assert run.utc_start is None
    assert len(run.imus) == 4
    for name, file in run.files.items():
        assert Path(file).is_file()
        assert_tables_equal(run[name], parse_csv_text(Path(file)))
    assert list(run["imu1"]) == ["t", "fx", "fy", "fz", "wx", "wy", "wz"]
    assert len(run["imu1"]["t"]) == 6000 and run["imu1"]["t"][-1] == 59.99


def test_the_estimate_when_present(example_run):
    run_cli("estimate", example_run, "-q", "--pipeline", "aided")
    run = iceload.read_run(example_run)
    assert list(run)[-1] == "estimate"
    assert_tables_equal(run["estimate"], parse_csv_text(example_run / "estimate.csv"))
    assert np.isnan(run["estimate"]["nis_gnss"]).any()  # NaN is read as NaN


def test_truth_and_speed_log_when_present(speed_log_run):
    run = iceload.read_run(speed_log_run)
    assert "speed_log" in run and "estimate" not in run
    assert [n for n in run if n.startswith("truth/")] == ["truth/loads", "truth/motion"]
    for name in ("speed_log", "gnss", "truth/loads", "truth/motion"):
        assert_tables_equal(run[name], parse_csv_text(Path(run.files[name])))
    assert list(run["gnss"])[-2:] == ["fix_quality", "hdop"]
    assert "ice_X" in run["truth/loads"]


def test_a_utc_column_with_utc_start(example_run):
    (example_run / "sensors/utc_start.txt").write_text(
        "unix 1440072000.5\niso 2015-08-20T12:00:00.500Z\n")
    run_cli("estimate", example_run, "-q")  # writes its own utc column
    run = iceload.read_run(example_run)
    assert run.utc_start == 1440072000.5
    for name, table in run.items():
        assert list(table)[:2] == ["t", "utc"], name
        assert np.array_equal(table["utc"], table["t"] + 1440072000.5), name
    assert list(run["estimate"]).count("utc") == 1


def test_spreadsheet_quirks_as_the_project_reads_them(example_run):
    imu = example_run / "sensors/imu3.csv"
    text = imu.read_text()
    before = iceload.read_run(example_run)["imu3"]
    imu.write_bytes(b"\xef\xbb\xbf" + text.replace("\n", "\r\n").encode())  # BOM and CRLF
    assert_tables_equal(iceload.read_run(example_run)["imu3"], before)
    imu.write_text(text.replace(",", ";"))
    with pytest.raises(iceload.InputError, match=r"imu3\.csv:1: the separator is ';'"):
        iceload.read_run(example_run)


def test_frames_with_pandas(example_run):
    pandas = pytest.importorskip("pandas")
    run = iceload.read_run(example_run)
    frames = run.frames
    assert list(frames) == list(run)
    for name, df in frames.items():
        assert isinstance(df, pandas.DataFrame)
        assert list(df.columns) == list(run[name])
        assert np.array_equal(df["t"].to_numpy(), run[name]["t"])
    assert list(iceload.read_run(example_run, pandas=True)) == list(run)
    gnss = iceload.read_csv(example_run / "sensors/gnss.csv", pandas=True)
    assert np.array_equal(gnss["lat"].to_numpy(), run["gnss"]["lat"])
