#!/usr/bin/env bash
# Set up, build, and relocate one shipped scan of the museum dataset, printing the result.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh > /dev/null
frame=${1:-3}
echo "truth of frame $frame: $(python3 -c "import json,sys; print(json.load(open('data/datasets/museum-scans.json'))['frames'][$frame]['truth'])")"
build/bin/echoloc relocate --map maps/environments/museum.json --log data/datasets/museum-scans.json --frame "$frame"
