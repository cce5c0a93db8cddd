#!/usr/bin/env bash
# Checks the server's published contracts with the real tools: /metrics with
# Prometheus's `promtool check metrics`, /api/openapi.json with swagger-cli.
# Usage: contract_test.sh DOORNAV_BINARY REPO
set -euo pipefail
bin=$1
repo=$2
tmp=$(mktemp -d)
source "$repo/scripts/serve_helper.sh"
trap 'stop_server; rm -rf "$tmp"' EXIT
start_server "$bin" "$repo/maps/room-two-doors.scenario.json"
url=$server_url
curl -sf "$url/api/state" > /dev/null
curl -sf "$url/metrics" > "$tmp/metrics"
promtool check metrics < "$tmp/metrics"
echo "promtool: /metrics ok"
curl -sf "$url/api/openapi.json" > "$tmp/openapi.json"
node "$repo/tests/web/node_modules/@apidevtools/swagger-cli/bin/swagger-cli.js" validate "$tmp/openapi.json"
echo "1 passed, 0 failed"
