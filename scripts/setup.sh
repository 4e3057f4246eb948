#!/usr/bin/env bash
# Installs what Echoloc needs from Debian packages (as root, or with sudo) and builds it into
# build/. Safe to run again: packages already present are not reinstalled.
set -euo pipefail
cd "$(dirname "$0")/.."
packages=(build-essential cmake libcgal-dev libeigen3-dev libceres-dev libboost-program-options-dev
          nlohmann-json3-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev python3
          libpugixml-dev chromium libpng-dev libyaml-cpp-dev
          libopenmpi-dev openmpi-bin  # optional: batch/evaluate over an MPI job (docs/mpi.md)
          clang libclang-rt-14-dev)  # clang: libFuzzer and sanitizers (scripts/fuzz.sh, sanitize.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo_cmd=""
  [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq "${missing[@]}"
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"
