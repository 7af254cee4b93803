"""Errors: a user-input error is iceload.InputError (a ValueError) with the C++ message, naming
file:line and the key; other errors of the library are RuntimeError."""

import subprocess

import pytest

import iceload
from helpers import LIBRARY, cli_path, needs_simulator


def cli_error(*args) -> str:
    r = subprocess.run([cli_path(), *map(str, args)], capture_output=True, text=True)
    assert r.returncode != 0
    return r.stderr


def test_input_error_is_a_value_error():
    assert issubclass(iceload.InputError, ValueError)
    assert iceload.InputError.__module__ == "iceload"


def test_a_bad_key_in_vessel_toml(example_run):
    vessel = example_run / "vessel.toml"
    lines = vessel.read_text().splitlines(keepends=True)
    at = lines.index("[ship]\n") + 1
    lines.insert(at, "bogus_key = 1\n")
    vessel.write_text("".join(lines))
    for call in (lambda: iceload.read_run(example_run),
                 lambda: iceload.estimate(example_run),
                 lambda: iceload.Estimator(vessel)):
        with pytest.raises(iceload.InputError) as e:
            call()
        message = str(e.value)
        assert f"vessel.toml:{at + 1}" in message and "bogus_key" in message, message
        assert message in cli_error("estimate", example_run, "-q")


def test_an_imu_csv_with_a_non_number(example_run):
    imu = example_run / "sensors/imu2.csv"
    lines = imu.read_text().splitlines(keepends=True)
    fields = lines[4].split(",")
    fields[2] = "abc"
    lines[4] = ",".join(fields)
    imu.write_text("".join(lines))
    expected = f"{imu}:5: column 'fy': 'abc' is not a number"
    with pytest.raises(iceload.InputError) as e:
        iceload.read_run(example_run)
    assert str(e.value) == expected
    with pytest.raises(iceload.InputError) as e:
        iceload.estimate(example_run, "aided")
    assert str(e.value) == expected
    assert expected in cli_error("estimate", example_run, "-q", "--pipeline", "aided")


def test_bad_options_and_arguments(example_run):
    with pytest.raises(iceload.InputError, match=r"<options>:2.*bogus"):
        iceload.estimate(example_run, options="[attitude]\nbogus = 1\n")
    with pytest.raises(iceload.InputError, match=r"<options>:2.*bogus"):
        iceload.Estimator(example_run / "vessel.toml", options="[attitude]\nbogus = 1\n")
    with pytest.raises(iceload.InputError, match=r"nope\.toml: "):
        iceload.estimate(example_run, options="nope.toml")
    with pytest.raises(iceload.InputError,
                       match=r"^pipeline: unknown pipeline 'kalman' \(known: paper, aided\)$"):
        iceload.estimate(example_run, pipeline="kalman")
    with pytest.raises(iceload.InputError, match="cannot smooth"):
        iceload.estimate(example_run, pipeline="paper", smooth=True)
    with pytest.raises(iceload.InputError, match="not a run directory"):
        iceload.read_run(example_run / "nowhere")


@needs_simulator
def test_other_errors_are_runtime_errors(tmp_path):
    not_a_dir = tmp_path / "file"
    not_a_dir.write_text("")
    with pytest.raises(RuntimeError) as e:
        iceload.run(LIBRARY / "oden_miz_short.toml", not_a_dir / "run", duration=1.0)
    assert not isinstance(e.value, iceload.InputError)


@pytest.mark.skipif(iceload.has_simulator, reason="built with the simulator")
def test_without_the_simulator_the_testbed_says_so(tmp_path):
    for call in (lambda: iceload.simulate(LIBRARY / "oden_miz_short.toml", tmp_path / "run"),
                 lambda: iceload.score(tmp_path),
                 lambda: iceload.run(LIBRARY / "oden_miz_short.toml", tmp_path / "run")):
        with pytest.raises(RuntimeError, match="ICELOAD_BUILD_SIMULATOR=OFF"):
            call()
