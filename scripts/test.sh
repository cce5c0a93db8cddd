#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test, then the whole suite
# again under ASan + UBSan (scripts/sanitize.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
bash scripts/build.sh
ctest --test-dir build --output-on-failure --parallel "$(nproc)"
# The same suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
bash scripts/sanitize.sh --parallel "$(nproc)"
