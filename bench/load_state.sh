#!/usr/bin/env bash
# Bounded loopback load test of a live `doornav serve` (session running):
# GET /api/state with wrk, 2 threads, 64 connections, 10 s; prints requests/s
# and the latency percentiles. Only 127.0.0.1 is ever targeted.
# Usage: bench/load_state.sh [build/app/doornav] [seconds]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/app/doornav}
secs=${2:-10}
tmp=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$tmp"' EXIT
"$bin" serve --port 0 --log-level warn > "$tmp/out" &
pid=$!
for _ in $(seq 100); do
  port=$(grep -o '127.0.0.1:[0-9]*' "$tmp/out" | cut -d: -f2 || true)
  [[ -n "$port" ]] && break
  sleep 0.1
done
[[ -n "$port" ]] || { echo "server did not start"; exit 1; }
sleep 1
echo "cores: $(nproc); server: $bin serve (corridor-partial, session running)"
wrk -t2 -c64 -d"${secs}s" --timeout 5s --latency "http://127.0.0.1:$port/api/state"
rss=$(ps -o rss= -p "$pid")
echo "server RSS after the run: $((rss / 1024)) MiB"
