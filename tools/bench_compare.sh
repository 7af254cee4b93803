#!/usr/bin/env bash
# Compare two builds of a Google Benchmark program on a noisy machine: run them alternately
# (A, B, A, B, ...) so that both see the same drift of the machine, and print per benchmark and
# counter the median, minimum and maximum over the rounds.
#
#   tools/bench_compare.sh OLD_BINARY NEW_BINARY [FILTER] [ROUNDS] [COUNTER]
#   tools/bench_compare.sh /tmp/bench_simulator_old build/bench/bench_simulator BM_RealTimeFactor 5 rtf
#
# FILTER is passed as --benchmark_filter (default: all); COUNTER is the user counter to compare
# (default rtf, the simulated seconds per CPU second of bench_simulator). BENCH_CPU=N pins every
# run to CPU N (taskset): on the 2-core VM of docs/performance.md CPU 0 repeats itself, CPU 1 not.
set -euo pipefail
if [[ $# -lt 2 ]]; then
  sed -n '2,12p' "$0" >&2
  exit 2
fi
old=$1 new=$2 filter=${3:-.} rounds=${4:-3} counter=${5:-rtf}
for b in "$old" "$new"; do
  [[ -x $b ]] || { echo "bench_compare: $b: not an executable" >&2; exit 2; }
done
pin=()
[[ -n ${BENCH_CPU:-} ]] && pin=(taskset -c "$BENCH_CPU")
out=$(mktemp)
trap 'rm -f "$out"' EXIT
for ((r = 1; r <= rounds; ++r)); do
  for tag in old new; do
    bin=$old
    [[ $tag == new ]] && bin=$new
    "${pin[@]}" "$bin" --benchmark_filter="$filter" 2>/dev/null |
      awk -v tag="$tag" -v c="$counter" '$1 ~ /^BM_/ {
        for (i = 2; i <= NF; ++i) if (index($i, c "=") == 1) {
          v = substr($i, length(c) + 2); sub(/[^0-9.eE+-].*$/, "", v); print $1, tag, v } }' >>"$out"
  done
  echo "bench_compare: round $r of $rounds done" >&2
done
printf '%-45s %5s %10s %10s %10s\n' benchmark build median min max
sort -k1,1 -k2,2r -k3,3g "$out" | awk '
  function flush() { if (n) printf "%-45s %5s %10.4g %10.4g %10.4g\n", key, tag, (n % 2 ? v[(n + 1) / 2] : 0.5 * (v[n / 2] + v[n / 2 + 1])), v[1], v[n] }
  { k = $1 " " $2; if (k != last) { flush(); n = 0; last = k; key = $1; tag = $2 } v[++n] = $3 }
  END { flush() }'
