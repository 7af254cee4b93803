#!/usr/bin/env bash
# The estimator's tests, the run directory's (the CSV reader's and writer's threads) and live's
# (sockets, threads, the alignment) under AddressSanitizer and UndefinedBehaviorSanitizer.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
cmake --preset asan -DICELOAD_BUILD_SIMULATOR=OFF >/dev/null
cmake --build --preset asan -j "$(nproc)" --target estimator_tests rundir_tests live_tests iceload
ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ctest --test-dir build-asan -j 2 -L 'estimator_tests|rundir_tests|live_tests' --output-on-failure
