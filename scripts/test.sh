#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test, then the suite
# again under ASan + UBSan (scripts/sanitize.sh; without the two random-world
# sweeps, see there).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
# The suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
bash scripts/sanitize.sh --parallel "$(nproc)"
