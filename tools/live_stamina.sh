#!/usr/bin/env bash
# Latency and stamina of `iceload live` (docs/live.md, docs/performance.md): the paper's case
# (scenarios/library/oden_miz.toml, 2800 s, 100 Hz, four IMUs) replayed ×SPEED (default 10, i.e.
# 1 000 IMU epochs/s) over TCP into `iceload live` for its whole length, with the bridge page
# served, a page client that connects and never reads, and the JSON lines sent to a UDP port
# nobody reads. Prints live's account (latency p50/p99 from an epoch's release to its output,
# memory after 1 s and at the end, drops) and compares the lines sent with the lines read.
# Usage: tools/live_stamina.sh [RUN_DIR] (simulated once into build/live-stamina/ when not given)
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cli=$root/build/scenarios/iceload
out=$root/build/live-stamina
mkdir -p "$out"
run=${1:-$out/oden_miz}
if [ ! -d "$run" ]; then
  "$cli" simulate "$root/scenarios/library/oden_miz.toml" -o "$run"
fi
speed=${SPEED:-10}
pipeline=${PIPELINE:-aided}
port=${PORT:-47311}
http=$((port + 1))
junk=$((port + 2))

"$cli" live --listen "tcp://127.0.0.1:$port" --vessel "$run/vessel.toml" --pipeline "$pipeline" \
  -o "$out/live.csv" --http "$http" --json-out "udp://127.0.0.1:$junk" --idle-exit 3 -q \
  >"$out/live.txt" 2>"$out/live.err" &
live=$!
sleep 1
# a page client that stops reading: connected, the request sent, nothing read
exec 3<>"/dev/tcp/127.0.0.1/$http"
printf 'GET /events HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n' >&3
"$cli" replay "$run" --to "tcp://127.0.0.1:$port" --speed "$speed" -q | tee "$out/replay.txt"
wait "$live"
exec 3>&-
cat "$out/live.txt"
sent=$(awk '/^sent/ {print $2 + $6}' "$out/replay.txt")
read=$(awk '/ lines: / {print $1; exit}' "$out/live.txt")
echo "stamina: lines sent $sent, read $read"
[ "$sent" = "$read" ] || { echo "stamina: LINES LOST over TCP" >&2; exit 1; }
