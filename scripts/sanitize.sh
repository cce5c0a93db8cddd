#!/usr/bin/env bash
# Builds doornav with AddressSanitizer + UndefinedBehaviorSanitizer into
# build-asan/ and runs the test suite there (the browser test drives the
# sanitized `doornav serve`). Any report fails the run. CI runs this.
# The two random-world sweeps (ctest label "sweep": bench/mapping_worlds.py
# on 18 worlds) are left out: they check how many doors are found, which
# the Release pass does, and the mapper's code they run is run here by
# mapping_test's 68 tests on the same kind of worlds. Sanitized, they ran
# 111 and 97 s, the two longest tests of the pass.
# Usage: scripts/sanitize.sh [ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
# -O1 -g1: quick to build (CI builds this from scratch), line numbers in
# every report.
cmake -S . -B build-asan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" \
  -DCMAKE_CXX_FLAGS="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" -DDOORNAV_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan --parallel "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1
# ASan's quarantine keeps freed memory resident: the load test's RSS bound
# means nothing here (it still runs, for memory errors under load).
export DOORNAV_LOAD_RSS_GROWTH_MIB=4096
ctest --test-dir build-asan --output-on-failure --label-exclude sweep "$@"
