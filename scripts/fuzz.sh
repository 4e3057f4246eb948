#!/usr/bin/env bash
# Fuzzing (tests/fuzz): builds the libFuzzer targets with clang into build-fuzz/ and runs each
# for SECONDS (default 60) from a fresh corpus of its seeds: tests/data/fuzz/<target>/ (seeds
# and regression inputs) plus the inputs tests/fuzz/CMakeLists.txt lists (good and bad files,
# shipped maps and logs, CARMEN samples, bad results). Prints the executions of each target;
# fails if any finds a crash, a hang (> 30 s on one input) or a sanitizer report, keeping the
# input in build-fuzz/findings/ (add it to tests/data/fuzz/<target>/ once fixed).
#   bash scripts/fuzz.sh [seconds per target]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
build=build-fuzz
names=(map_reader log_reader carmen_reader result_reader relocate_scan)
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
      -DECHOLOC_BUILD_FUZZERS=ON -DECHOLOC_BUILD_TESTS=OFF -DECHOLOC_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build" -j"$(nproc)" --target "${names[@]/#/fuzz_}"

seeds() {  # the seed files of target $1
  local own=tests/data/fuzz/$1
  if [ -d "$own" ]; then find "$own" -type f ! -name '*.md'; fi
  case $1 in
    map_reader) ls tests/data/good-map.json tests/data/bad/map-* maps/environments/*.json ;;
    log_reader) ls tests/data/good-log.json tests/data/bad/log-* data/datasets/*-scans.json ;;
    carmen_reader) ls tests/data/carmen/*.log* ;;
    result_reader) ls tests/data/bad/result-* ;;
  esac
}

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$build/findings"
failed=()
export ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1
for name in "${names[@]}"; do
  corpus=$work/$name
  mkdir -p "$corpus"
  seeds "$name" | while read -r f; do cp "$f" "$corpus/"; done
  options=()
  [ -f "tests/fuzz/$name.dict" ] && options=(-dict="tests/fuzz/$name.dict")
  [ "$name" = relocate_scan ] && options=(-max_len=512)  # 3 frames of 48 sonars: 299 bytes
  log=$build/findings/$name.log
  status=0
  "$build/bin/fuzz_$name" "$corpus" "${options[@]}" -max_total_time="$seconds" -timeout=30 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$build/findings/$name-" > "$log" 2>&1 || status=$?
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  echo "fuzz_$name: ${runs:-?} executions in ${seconds} s, corpus $(ls "$corpus" | wc -l) inputs, exit $status"
  if [ "$status" -ne 0 ]; then
    failed+=("$name")
    grep -E 'ERROR|runtime error|check failed|Test unit written' "$log" | head -5 || true
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzzing found problems in: ${failed[*]} (inputs and logs in $build/findings/)"
fi
echo "fuzzing: $((${#names[@]} - ${#failed[@]})) passed, ${#failed[@]} failed"
[ ${#failed[@]} -eq 0 ]
