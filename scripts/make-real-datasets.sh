#!/usr/bin/env bash
# Regenerates the real-data maps and pseudo-sonar logs from the raw Radish laser logs in
# data/real/raw/ (deterministic: fixed seeds). For each log: maps/real/<name>_real.json, the
# feature map extracted from all its scans (`echoloc map extract`); data/real/<name>-sonar.json,
# one pseudo-sonar frame per scan with truth and drifting odometry (`echoloc import carmen`,
# B21 ring); docs/real-maps-<name>.svg, the map drawn over the laser points.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${ECHOLOC:-build/bin/echoloc}
mkdir -p maps/real data/real docs
for entry in infinite-corridor:infinite_corridor:0.25 csail:csail:0.1 intel:intel:0.1; do
  IFS=: read -r raw name dot <<< "$entry"
  log=data/real/raw/$raw-corrected.log.gz
  $bin map extract --carmen "$log" --out maps/real/${name}_real.json --name "${name}_real" \
    --svg docs/real-maps-$name.svg --svg-dot "$dot"
  $bin import carmen --in "$log" --out data/real/$name-sonar.json --ring b21 --seed 8
done
ls -l maps/real data/real docs/real-maps-*.svg
