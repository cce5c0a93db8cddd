#!/usr/bin/env bash
# Checks the server's published contracts with the real tools: /metrics with
# Prometheus's `promtool check metrics`, /api/openapi.json with swagger-cli.
# Usage: contract_test.sh DOORNAV_BINARY REPO
set -euo pipefail
bin=$1
repo=$2
tmp=$(mktemp -d)
trap 'kill "$pid" 2>/dev/null || true; rm -rf "$tmp"' EXIT
"$bin" serve "$repo/maps/room-two-doors.scenario.json" --port 0 --log-level warn > "$tmp/out" &
pid=$!
for _ in $(seq 100); do
  port=$(grep -o '127.0.0.1:[0-9]*' "$tmp/out" | cut -d: -f2 || true)
  [[ -n "$port" ]] && break
  sleep 0.1
done
[[ -n "$port" ]] || { echo "server did not start"; exit 1; }
url="http://127.0.0.1:$port"
curl -sf "$url/api/state" > /dev/null
curl -sf "$url/metrics" > "$tmp/metrics"
promtool check metrics < "$tmp/metrics"
echo "promtool: /metrics ok"
curl -sf "$url/api/openapi.json" > "$tmp/openapi.json"
node "$repo/tests/web/node_modules/@apidevtools/swagger-cli/bin/swagger-cli.js" validate "$tmp/openapi.json"
echo "1 passed, 0 failed"
