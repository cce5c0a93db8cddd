#!/usr/bin/env bash
# Bounded loopback load test of a live `doornav serve` (session running):
# wrk with 64 connections on GET /api/state, then on GET /api/map.png, while
# 50 SSE clients keep connecting to /api/events and leaving after 0.3-2 s.
# Reports requests/s, latency percentiles, errors, and the server's RSS
# before and after. Only 127.0.0.1 is ever targeted.
#
# Usage: bench/load.sh [--check] [--seconds S] [--json REPORT] [BINARY]
#   --check   exit 1 on any error (non-2xx, socket error, failed SSE client)
#             or if RSS grows by more than 64 MiB (ctest server_load;
#             DOORNAV_LOAD_RSS_GROWTH_MIB changes the bound: scripts/sanitize.sh
#             raises it, as ASan's quarantine keeps freed memory resident)
set -euo pipefail
repo=$(cd "$(dirname "$0")/.." && pwd)
bin="$repo/build/app/doornav"
secs=10
check=0
report=""
while (($#)); do
  case $1 in
    --check) check=1 ;;
    --seconds) secs=$2; shift ;;
    --json) report=$2; shift ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) bin=$1 ;;
  esac
  shift
done
command -v wrk >/dev/null || { echo "load: wrk is missing (apt-get install wrk)" >&2; exit 2; }
tmp=$(mktemp -d)
source "$repo/scripts/serve_helper.sh"
trap 'touch "$tmp/stop"; stop_server; wait; rm -rf "$tmp"' EXIT
start_server "$bin"
sleep 1
rss_before=$(server_rss_mib)
echo "cores: $(nproc); server: doornav serve (corridor-partial, session running); RSS $rss_before MiB"

# 50 SSE clients, each reconnecting until told to stop. curl exit 28 is our
# own --max-time (the client leaving): with an event received the session
# counts as good, without one (left before the first event came, possible
# for a 0.3 s client on a loaded machine) as early. Any other exit (refused,
# reset, an HTTP error status with -f) is a failure.
sse_client() {
  local i=$1 ok=0 early=0 bad=0
  while [[ ! -f "$tmp/stop" ]]; do
    local t rc=0
    t=$(awk -v r="$RANDOM" 'BEGIN { printf "%.1f", 0.3 + (r % 18) / 10 }')
    rm -f "$tmp/sse_$i.out"
    curl -sfN --max-time "$t" -o "$tmp/sse_$i.out" "$server_url/api/events" || rc=$?
    if [[ $rc -ne 28 ]]; then
      bad=$((bad + 1))
    elif [[ -f "$tmp/sse_$i.out" ]] && grep -q "event: state" "$tmp/sse_$i.out"; then
      ok=$((ok + 1))
    else
      early=$((early + 1))
    fi
  done
  echo "$ok $early $bad" > "$tmp/sse_$i.count"
}
sse_pids=()
for i in $(seq 50); do
  sse_client "$i" &
  sse_pids+=($!)
done

run_wrk() {
  local route=$1
  wrk -t2 -c64 -d"${secs}s" --timeout 5s --latency "$server_url$route" > "$tmp/wrk_${route//\//_}.txt"
  local f="$tmp/wrk_${route//\//_}.txt"
  local rps p50 p99 non2xx sockerr
  rps=$(awk '/Requests\/sec/ {print $2}' "$f")
  p50=$(awk '$1 == "50%" {print $2}' "$f")
  p99=$(awk '$1 == "99%" {print $2}' "$f")
  non2xx=$(awk '/Non-2xx/ {print $NF}' "$f")
  sockerr=$(awk '/Socket errors/ {gsub(",", ""); print $4 + $6 + $8 + $10}' "$f")
  echo "GET $route: ${rps} req/s, p50 $p50, p99 $p99, non-2xx ${non2xx:-0}, socket errors ${sockerr:-0}"
  echo "$route $rps $p50 $p99 ${non2xx:-0} ${sockerr:-0}" >> "$tmp/results"
}
run_wrk /api/state
run_wrk /api/map.png
touch "$tmp/stop"
wait "${sse_pids[@]}" 2>/dev/null || true
sse_ok=0
sse_early=0
sse_bad=0
for i in $(seq 50); do
  read -r ok early bad < "$tmp/sse_$i.count"
  sse_ok=$((sse_ok + ok))
  sse_early=$((sse_early + early))
  sse_bad=$((sse_bad + bad))
done
sleep 1
rss_after=$(server_rss_mib)
curl -sf "$server_url/api/health" > /dev/null || { echo "load: server not healthy after the run" >&2; exit 1; }
echo "SSE: 50 clients, $sse_ok sessions with events, $sse_early left before the first, $sse_bad failed"
echo "server RSS: $rss_before MiB before, $rss_after MiB after"

errors=$(awk '{s += $5 + $6} END {print s + 0}' "$tmp/results")
if [[ -n "$report" ]]; then
  python3 - "$tmp/results" "$report" "$sse_ok" "$sse_bad" "$rss_before" "$rss_after" "$secs" "$sse_early" <<'PY'
import json, os, sys
rows = [l.split() for l in open(sys.argv[1])]
out = {"cores": os.cpu_count(), "seconds_per_route": float(sys.argv[7]), "connections": 64,
       "routes": {r[0]: {"requests_per_s": float(r[1]), "p50": r[2], "p99": r[3],
                         "non_2xx": int(r[4]), "socket_errors": int(r[5])} for r in rows},
       "sse": {"clients": 50, "sessions": int(sys.argv[3]), "failed": int(sys.argv[4]),
               "left_before_first_event": int(sys.argv[8])},
       "rss_mib": {"before": int(sys.argv[5]), "after": int(sys.argv[6])}}
tmp = sys.argv[2] + ".tmp"
with open(tmp, "w") as f:
    json.dump(out, f, indent=2)
os.replace(tmp, sys.argv[2])
PY
fi
if ((check)); then
  fail=0
  ((errors == 0)) || { echo "load: $errors HTTP errors" >&2; fail=1; }
  ((sse_bad == 0)) || { echo "load: $sse_bad SSE sessions failed" >&2; fail=1; }
  ((sse_ok > 0)) || { echo "load: no SSE session got an event" >&2; fail=1; }
  growth_limit=${DOORNAV_LOAD_RSS_GROWTH_MIB:-64}
  ((rss_after - rss_before <= growth_limit)) || {
    echo "load: RSS grew by $((rss_after - rss_before)) MiB (limit $growth_limit)" >&2
    fail=1
  }
  ((fail == 0)) || exit 1
  echo "load: no errors, RSS flat"
fi
