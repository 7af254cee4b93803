#!/usr/bin/env bash
# End-to-end speed of `iceload estimate` (docs/performance.md, issue 20): the command as a user
# runs it on a 2800 s, 100 Hz, four-IMU run directory (the paper's case, simulated once into
# build/bench-estimate/ unless RUN_DIR is given), default columns, the output to a file. Each mode
# ROUNDS times (default 5); the median wall time and its × real time.
# Usage: tools/bench_estimate.sh [RUN_DIR]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cli=${CLI:-$root/build/scenarios/iceload}
out=$root/build/bench-estimate
mkdir -p "$out"
run=${1:-$out/oden_miz}
[ -d "$run" ] || "$cli" simulate "$root/scenarios/library/oden_miz.toml" -o "$run"
rounds=${ROUNDS:-5}
duration=$(awk -F, '!/^#/ && NR > 1 {t = $1} END {print t}' "$run/sensors/imu1.csv")
for mode in "paper" "aided" "aided --smooth"; do
  walls=()
  for ((i = 0; i < rounds; i++)); do
    start=$(date +%s.%N)
    # shellcheck disable=SC2086
    "$cli" estimate "$run" --pipeline $mode -o "$out/estimate.csv" -q 2>/dev/null
    walls+=("$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')")
  done
  median=$(printf '%s\n' "${walls[@]}" | sort -g | awk '{a[NR] = $1} END {print a[int((NR + 1) / 2)]}')
  printf '%-16s median %.2f s of %d (%s), %.0fx real time\n' "$mode" "$median" "$rounds" \
    "$(printf '%.2f ' "${walls[@]}")" "$(awk -v d="$duration" -v m="$median" 'BEGIN {print d / m}')"
done
