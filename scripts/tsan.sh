#!/usr/bin/env bash
# Builds doornav with ThreadSanitizer into build-tsan/ and runs the tests
# where threads meet: the HTTP server (handlers, SSE streams, the session
# runner), the MQTT bridge, and the session. Any data race fails the run.
# Usage: scripts/tsan.sh [ctest args]
set -euo pipefail
cd "$(dirname "$0")/.."
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
cmake -S . -B build-tsan "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" -DDOORNAV_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-tsan --parallel "$(nproc)" --target server_test mqtt_test navigation_test doornav
# halt_on_error: the first race fails the test that met it. Third-party
# libraries built without TSan (libmosquitto, cpp-httplib's .so) are covered
# only where their calls pass through our code.
# scripts/tsan.supp silences reports inside third-party code only (GDAL).
export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 history_size=4 suppressions=$PWD/scripts/tsan.supp"
ctest --test-dir build-tsan --output-on-failure -R "^(ServerTest|ServeCommandTest|MqttTest|MqttProcessTest|VehicleTest|SessionTest)\." "$@"
