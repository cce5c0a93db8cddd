# Sourced by the scripts that drive a live `doornav serve` on loopback.
# start_server BIN [serve args...]: starts it on a free port of 127.0.0.1 in
# the background and sets $server_pid, $server_port and $server_url; the
# caller's EXIT trap should call stop_server. Needs $tmp (a scratch folder).
start_server() {
  local bin=$1
  shift
  "$bin" serve --port 0 --log-level warn "$@" > "$tmp/server.out" 2> "$tmp/server.err" &
  server_pid=$!
  server_port=""
  for _ in $(seq 100); do
    server_port=$(grep -o '127.0.0.1:[0-9]*' "$tmp/server.out" | head -1 | cut -d: -f2 || true)
    [[ -n "$server_port" ]] && break
    sleep 0.1
  done
  if [[ -z "$server_port" ]]; then
    echo "server did not start:" >&2
    cat "$tmp/server.err" >&2
    return 1
  fi
  server_url="http://127.0.0.1:$server_port"
}

stop_server() {
  if [[ -n "${server_pid:-}" ]]; then
    kill "$server_pid" 2>/dev/null || true
    wait "$server_pid" 2>/dev/null || true
  fi
}

# Resident memory of the server in MiB.
server_rss_mib() {
  echo $(($(ps -o rss= -p "$server_pid") / 1024))
}
