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
  # tests and benchmarks (python3-jsonschema validates the VDA 5050 messages)
  libgtest-dev libgmock-dev libbenchmark-dev python3 python3-jsonschema curl
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages already installed"
  exit 0
fi

SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
