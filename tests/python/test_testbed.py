"""simulate, score and run: the commands' library functions, the same files as the commands."""

import json
import shutil

import pytest

import iceload
from helpers import SPEED_LOG_SCENARIO, needs_simulator, run_cli

pytestmark = needs_simulator


def scenario_file(tmp_path, text=SPEED_LOG_SCENARIO):
    f = tmp_path / "scenario.toml"
    f.write_text(text)
    return f


def files_of(d):
    return {p.relative_to(d): p.read_bytes() for p in sorted(d.rglob("*")) if p.is_file()}


def test_simulate_writes_what_the_command_writes(tmp_path):
    scenario = scenario_file(tmp_path)
    summary = iceload.simulate(scenario, tmp_path / "py", seed=3, duration=8.0)
    assert summary["simulated"] == pytest.approx(8.0) and summary["steps"] > 0
    assert len(summary["mean_ice"]) == 6
    run_cli("simulate", scenario, "-o", tmp_path / "cli", "--seed", 3, "--duration", 8, "-q")
    py, cli = files_of(tmp_path / "py"), files_of(tmp_path / "cli")
    assert "sensors/imu1.csv" in map(str, py)
    assert py == cli


def test_score_writes_metrics_json(speed_log_run, tmp_path):
    run_dir = tmp_path / "run"
    shutil.copytree(speed_log_run, run_dir)
    iceload.estimate(run_dir, "aided", output=run_dir / "estimate.csv")
    metrics = iceload.score(run_dir, skip=5.0)
    assert list(metrics["dofs"]) == ["X", "Y", "K", "N"]  # the DoFs aided estimates
    assert json.loads((run_dir / "metrics.json").read_text()) == metrics
    written = (run_dir / "metrics.json").read_bytes()
    run_cli("score", run_dir, "--skip", 5)
    assert (run_dir / "metrics.json").read_bytes() == written


def test_run_the_closed_loop(tmp_path):
    out = tmp_path / "run"
    r = iceload.run(scenario_file(tmp_path), out, duration=20.0, smooth=True)
    assert r["metrics"]["pipeline"] == "aided --smooth"
    assert json.loads((out / "metrics.json").read_text()) == r["metrics"]
    assert r["simulation"]["simulated"] == pytest.approx(20.0)
    assert r["calibration"] is None and r["identified"] is False  # calibration = "none"
    assert (out / "scenario.toml").is_file() and not (out / "report").exists()
    run = iceload.read_run(out)
    assert {"estimate", "truth/loads", "speed_log"} <= set(run)


def test_overrides_are_checked(tmp_path):
    scenario = scenario_file(tmp_path)
    with pytest.raises(iceload.InputError, match="seed: must be non-negative, got -1"):
        iceload.simulate(scenario, tmp_path / "run", seed=-1)
    with pytest.raises(iceload.InputError, match=r"duration: must be within \[0, 1e6\] s"):
        iceload.run(scenario, tmp_path / "run", duration=-2.0)
    with pytest.raises(iceload.InputError, match="smooth: pipeline 'paper' cannot smooth"):
        iceload.run(scenario, tmp_path / "run", pipeline="paper", smooth=True)
