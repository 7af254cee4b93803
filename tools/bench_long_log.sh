#!/usr/bin/env bash
# Logs of days (docs/performance.md, issue 20): a continuous synthetic log of HOURS (default 24) at
# 100 Hz, four IMUs (tests/support/make_long_run.cpp: no concatenation, no jump), written once into
# build/bench-long/ (≈ 180 MB of input per hour), then estimated by the command as a user runs it:
# aided causal and aided --smooth, each to CSV and to .npy. Reports wall time, × real time and
# the peak resident memory (GNU time). The smoother's history goes to $TMPDIR (≈ 0.6 GB per hour
# of log beside the ≈ 0.35 GB per hour of output; it is unlinked, nothing is left).
# Usage: tools/bench_long_log.sh [HOURS]
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cli=${CLI:-$root/build/scenarios/iceload}
hours=${1:-24}
out=$root/build/bench-long
mkdir -p "$out"
run=$out/run-${hours}h
seconds=$(awk -v h="$hours" 'BEGIN {print h * 3600}')
if [ ! -d "$run" ]; then
  start=$(date +%s.%N)
  "$root/build/tests/make_long_run" "$run.tmp" "$seconds"
  mv "$run.tmp" "$run"
  printf 'generated %s h in %.1f s (%s)\n' "$hours" \
    "$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN {print b - a}')" "$(du -sh "$run" | cut -f1)"
fi
for mode in "aided" "aided --smooth"; do
  for ext in csv npy; do
    # shellcheck disable=SC2086
    /usr/bin/time -f '%e %M' -o "$out/time.txt" \
      "$cli" estimate "$run" --pipeline $mode -o "$out/estimate.$ext" -q 2>/dev/null
    read -r wall rss_kb <"$out/time.txt"
    printf '%-16s -> .%s  %7.1f s  %6.0fx real time  peak %5.0f MiB  output %s\n' "$mode" "$ext" \
      "$wall" "$(awk -v d="$seconds" -v w="$wall" 'BEGIN {print d / w}')" \
      "$(awk -v k="$rss_kb" 'BEGIN {print k / 1024}')" "$(du -h "$out/estimate.$ext" | cut -f1)"
    rm -f "$out/estimate.$ext"
  done
done
