#!/usr/bin/env bash
# Installs exactly the Debian packages doornav's build and tests need.
# Idempotent: packages already installed are skipped, and `apt-get update` runs
# only when something is missing. Run as root (or with sudo available).
set -euo pipefail

packages=(
  # build
  cmake g++ ninja-build pkg-config
  # libraries (DESIGN.md "Dependencies")
  libompl-dev libboost-serialization-dev libboost-filesystem-dev libboost-system-dev
  libeigen3-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-imgcodecs-dev
  libcpp-httplib-dev nlohmann-json3-dev libyaml-cpp-dev libcli11-dev libspdlog-dev
  zlib1g-dev
  # MQTT for the VDA 5050 fleet interface; the broker and its clients for the tests
  libmosquitto-dev mosquitto mosquitto-clients
  # tests and benchmarks (python3-jsonschema validates the VDA 5050 messages)
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-jsonschema curl
  # the browser test: Debian's chromium, driven by npm playwright-core
  chromium
  # fuzzing (scripts/fuzz.sh): clang's libFuzzer and sanitizer runtimes
  clang libclang-rt-14-dev
  # the experiments' plots
  gnuplot-nox
  # the server's contract and load checks: promtool (Prometheus), wrk
  prometheus wrk
)

# Node.js runs the browser test; machines of this kind come with it, a bare
# Debian gets Debian's.
if ! command -v node >/dev/null 2>&1; then packages+=(nodejs npm); fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} Debian packages already installed"
else
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# npm packages of tests/web: playwright-core for the browser test (never a
# downloaded browser: the test launches Debian's /usr/bin/chromium) and
# swagger-cli, which validates the server's OpenAPI description.
web_tests="$(dirname "$0")/../tests/web"
if [[ ! -d "$web_tests/node_modules/playwright-core" || ! -d "$web_tests/node_modules/@apidevtools/swagger-cli" ]]; then
  echo "setup: npm install (tests/web)"
  (cd "$web_tests" && npm install --no-audit --no-fund --loglevel=error)
fi
