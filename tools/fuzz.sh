#!/usr/bin/env bash
# The parsers' libFuzzer targets (tests/fuzz, docs/fuzzing.md), built with clang under ASan and
# UBSan, each run for an equal share of ICELOAD_FUZZ_SECONDS (default 270 s for all of them).
# Fails on any finding: a crash, a sanitizer's report, an exception other than InputError, a
# broken round trip, an input slower than 10 s or a process above 2 GB. The inputs of findings
# are kept in build-fuzz/findings/; the corpus grown so far in build-fuzz/fuzz-corpus/.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
export CC=clang CXX=clang++
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "${ICELOAD_JOBS:-2}"

# an equal share of the time for each target with a seed corpus
mapfile -t targets < <(ls tests/fuzz/corpus)
total=${ICELOAD_FUZZ_SECONDS:-270}
per=$((total / ${#targets[@]}))
findings=build-fuzz/findings
mkdir -p "$findings"
echo "fuzz: ${#targets[@]} targets, ${per} s each"

status=0
start=$SECONDS
for t in "${targets[@]}"; do
  corpus=build-fuzz/fuzz-corpus/$t
  log=build-fuzz/fuzz-$t.log
  mkdir -p "$corpus"
  # the grown corpus first (new inputs go there), the seeds read only
  if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "build-fuzz/tests/fuzz/fuzz_$t" "$corpus" "tests/fuzz/corpus/$t" -max_total_time="$per" \
    -timeout=10 -rss_limit_mb=2048 -max_len=16384 -artifact_prefix="$findings/$t-" \
    -print_final_stats=1 >"$log" 2>&1; then
    echo "fuzz: FINDING in $t (log $log):"
    grep -v '^#' "$log" | tail -40
    status=1
  fi
  runs=$(awk '/stat::number_of_executed_units/ {print $2}' "$log")
  printf 'fuzz: %-13s %9s executions, corpus %s inputs\n' "$t" "${runs:-?}" \
    "$(find "$corpus" -type f | wc -l)"
done
echo "fuzz: $((SECONDS - start)) s in all; $([ $status = 0 ] && echo 'no findings' || echo 'FINDINGS')"
exit $status
