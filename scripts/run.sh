#!/usr/bin/env bash
# Installs what is missing, builds, and runs the main job: the server.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
exec ./build/app/doornav serve "$@"
