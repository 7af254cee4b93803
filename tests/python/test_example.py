"""python/examples/plot_ice_load.py runs and writes its PNG."""

import subprocess
import sys

import pytest

from helpers import LIBRARY, SOURCE_DIR, needs_simulator

pytest.importorskip("matplotlib")


@needs_simulator
def test_plot_ice_load(tmp_path):
    png = tmp_path / "ice_load.png"
    r = subprocess.run([sys.executable, str(SOURCE_DIR / "python/examples/plot_ice_load.py"),
                        str(png), "--scenario", str(LIBRARY / "oden_miz_short.toml"),
                        "--duration", "30"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10_000
