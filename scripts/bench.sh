#!/usr/bin/env bash
# Builds and runs the benchmark suite (tests/bench, Google Benchmark): the raw figures go to
# build/bench.json, the tables to stdout and docs/benchmarks.md, the cost-against-features curve
# to docs/scaling.svg (scripts/bench_report.py; no third-party Python).
#   bash scripts/bench.sh                       # the whole suite (several minutes on 2 cores)
#   bash scripts/bench.sh 'SingleScan|Scaling'  # only benchmarks matching a --benchmark_filter
# BUILD=dir picks the build directory (default build/).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
filter=${1:-.}
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DECHOLOC_BUILD_BENCHMARKS=ON >/dev/null
cmake --build "$build" -j"$(nproc)" --target echoloc_bench
"$build/bin/echoloc_bench" --benchmark_filter="$filter" --benchmark_out="$build/bench.json" \
  --benchmark_out_format=json --benchmark_counters_tabular=true
python3 scripts/bench_report.py "$build/bench.json" --table docs/benchmarks.md --svg docs/scaling.svg
