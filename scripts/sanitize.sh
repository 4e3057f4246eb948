#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer: builds into
# build-asan/ (RelWithDebInfo, no benchmarks; the compiler is $CXX or the default) and runs
# ctest there. Any sanitizer report aborts its test, so the run fails. Built without MPI
# (ECHOLOC_WITH_MPI=OFF): Open MPI's own allocations at init and finalize are leak reports under
# LeakSanitizer, so the MPI tests skip here; the segment loop they spread is the one tested.
#   bash scripts/sanitize.sh
set -euo pipefail
cd "$(dirname "$0")/.."
build=build-asan
flags="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DECHOLOC_BUILD_BENCHMARKS=OFF -DECHOLOC_WITH_MPI=OFF \
      -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" > /dev/null
cmake --build "$build" -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir "$build" --output-on-failure -j"$(nproc)"
