#!/usr/bin/env bash
# Set up a fresh Debian 12 machine, build iceload and run the main job: the paper's case with the
# open water before it (scenarios/library/oden_transit.toml: ten minutes of open water at three
# speeds and a turn, then the marginal ice zone for 2800 s) through the closed loop — simulate,
# calibrate, identify the ship from the open water, estimate with the aided pipeline and the
# identified model, score against the truth, then (--compare) estimate and score the same log with
# paper, aided and aided --smooth, each told the operator's model and the identified one, and
# write the HTML report. About 5.5 minutes after the build (5 min 26 s measured in a clean clone).
# Results: runs/oden_transit/ (report/index.html, metrics.json, estimate.csv, identification.txt,
# vessel.identified.toml, compare/, truth/, sensors/)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash tools/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release -j "$(nproc)" >/dev/null
# the Python package where Debian's /usr/bin/python3 finds it (docs/python.md)
cmake --install build --component python >/dev/null
build/scenarios/iceload run scenarios/library/oden_transit.toml -o runs/oden_transit --compare "$@"
echo "report: $root/runs/oden_transit/report/index.html"
