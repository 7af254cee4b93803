#!/usr/bin/env bash
# Set up a fresh Debian 12 machine, build iceload and run its test suite (the README's test
# command; .ci/run calls it). Long closed-loop tests carry the CTest label `long` and are left out
# here; run them with: ctest --preset release -L long
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
bash tools/setup.sh
cmake --preset release
cmake --build --preset release -j "$(nproc)"
# the Python package where Debian's /usr/bin/python3 finds it (docs/python.md)
cmake --install build --component python >/dev/null
ctest --preset release -j 2 --label-exclude long

# The installed package: another CMake project finds it and links iceload::estimator.
prefix=$(mktemp -d)
cmake --install build --prefix "$prefix" >/dev/null
cmake -S tests/install_consumer -B "$prefix/consumer-build" -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build "$prefix/consumer-build" >/dev/null
"$prefix/consumer-build/consumer"
rm -rf "$prefix"

# The installed Python package, imported by Debian's interpreter from anywhere.
(cd / && /usr/bin/python3 -c "import iceload; print('python: iceload', iceload.__file__)")
