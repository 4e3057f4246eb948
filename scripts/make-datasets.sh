#!/usr/bin/env bash
# Regenerates the shipped datasets under data/datasets/ from the shipped maps (deterministic:
# fixed seeds). For each environment: <env>-scans.json, 60 independent scans at random free
# poses with the realistic sonar and 3 people standing about; <env>-drive.json, a drive along
# <env>-path.json with drifting odometry, realistic sonar and 5 people.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${ECHOLOC:-build/bin/echoloc}
for env in box museum building1 building5 lobby7 infinite_corridor; do
  map=maps/environments/$env.json
  $bin simulate --map "$map" --random 60 --model realistic --people 3 --seed 11 --out data/datasets/$env-scans.json
  $bin simulate --map "$map" --path data/datasets/$env-path.json --model realistic --people 5 --seed 12 \
    --out data/datasets/$env-drive.json
done
ls -l data/datasets
