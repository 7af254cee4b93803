#!/usr/bin/env bash
# Install the Debian 12 packages iceload needs to build, test and report. Idempotent; run as root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev            # linear algebra
  libceres-dev             # least squares of `iceload identify`
  libbullet-dev            # rigid-body contacts (ships bullet-float64.pc)
  libtomlplusplus-dev      # vessel.toml / scenario files
  libcli11-dev             # the iceload command line
  libgeographiclib-dev     # lat/lon <-> local NED
  libfmt-dev               # text formatting
  libcairo2-dev            # plots
  libosmesa6-dev           # off-screen GL
  nlohmann-json3-dev       # metrics.json in reports
  libcpp-httplib-dev       # iceload live: the bridge page (HTTP + server-sent events)
  pybind11-dev python3-dev python3-numpy python3-pandas python3-pytest python3-matplotlib  # python/
  chromium                 # the report test opens the report headless
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  clang-format ccache
  time                     # tools/bench_long_log.sh: peak resident memory (GNU time -v)
  clang libclang-rt-14-dev # tools/fuzz.sh: libFuzzer and clang's ASan/UBSan runtimes
  slurm-wlm munge          # tests/slurm/run_slurm_test.sh: sweeps as a Slurm job array
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
echo "setup: all ${#packages[@]} packages present"
