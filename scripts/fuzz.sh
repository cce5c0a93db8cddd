#!/usr/bin/env bash
# Fuzzes every input parser with libFuzzer (clang + ASan + UBSan) for a set
# time each. Builds into build-fuzz/; the working corpus grows in
# build-fuzz/corpus/NAME (seeded from tests/fuzz/corpus/NAME), crashes land in
# build-fuzz/crashes/NAME. Copy a crash into tests/fuzz/corpus/NAME once it is
# fixed: `ctest -R fuzz_replay` then replays it in every test run.
#
# Usage: scripts/fuzz.sh [SECONDS_PER_TARGET (default 60)] [TARGET ...]
# Targets: ros_map scenario door_map run_log carmen_log http_body vda5050
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-60}"
shift || true
targets=("$@")
if ((${#targets[@]} == 0)); then
  targets=(ros_map scenario door_map run_log carmen_log http_body vda5050)
fi
for tool in clang clang++; do
  command -v "$tool" >/dev/null || { echo "fuzz: $tool is missing (apt-get install clang libclang-rt-14-dev)" >&2; exit 2; }
done
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
flags="-fsanitize=address,undefined,fuzzer-no-link -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g -O1"
cmake -S . -B build-fuzz "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
  -DDOORNAV_BUILD_TESTS=OFF -DDOORNAV_BUILD_BENCHMARKS=OFF -DDOORNAV_FUZZ=ON > /dev/null
cmake --build build-fuzz --parallel "$(nproc)" --target $(printf '%s_fuzzer ' "${targets[@]}")

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for t in "${targets[@]}"; do
  corpus="build-fuzz/corpus/$t"
  crashes="build-fuzz/crashes/$t"
  mkdir -p "$corpus" "$crashes"
  cp -n tests/fuzz/corpus/"$t"/* "$corpus"/ 2>/dev/null || true
  echo "fuzz: $t for ${seconds}s"
  # -rss_limit_mb: a parser must refuse, not allocate, what it cannot hold.
  if build-fuzz/tests/fuzz/"$t"_fuzzer "$corpus" -max_total_time="$seconds" -rss_limit_mb=2048 \
      -max_len=65536 -artifact_prefix="$crashes/" -print_final_stats=1 \
      > "build-fuzz/$t.log" 2>&1; then
    grep -E "stat::number_of_executed_units|cov:" "build-fuzz/$t.log" | tail -2 | sed "s/^/  /"
  else
    echo "fuzz: $t FAILED (see build-fuzz/$t.log, inputs in $crashes)" >&2
    grep -E "ERROR|SUMMARY|runtime error" "build-fuzz/$t.log" | head -5 >&2
    failed+=("$t")
  fi
done
if ((${#failed[@]} > 0)); then
  echo "fuzz: crashes in: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: ${#targets[@]} targets, ${seconds}s each, no crash"
