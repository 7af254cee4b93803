#!/usr/bin/env bash
# Set up a fresh Debian 12 machine, build iceload and run the main job: the paper's case
# (scenarios/library/oden_miz.toml, Oden transiting the marginal ice zone for 2800 s) through the
# closed loop — simulate, calibrate, estimate with the paper pipeline, score against the truth,
# then (--compare) estimate and score the same log with paper, aided and aided --smooth, and write
# the HTML report. About 5 minutes on this 2-core machine after the build (4 min 17 s measured).
# Results: runs/oden_miz/ (report/index.html, metrics.json, estimate.csv, compare/, truth/, sensors/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" >/dev/null
build/scenarios/iceload run scenarios/library/oden_miz.toml -o runs/oden_miz --compare "$@"
echo "report: $root/runs/oden_miz/report/index.html"
