#!/usr/bin/env bash
# Set up, build, and relocate one shipped scan of the gallery dataset, printing the result.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh > /dev/null
frame=${1:-3}
echo "truth of frame $frame: $(python3 -c "import json,sys; print(json.load(open('data/datasets/gallery-scans.json'))['frames'][$frame]['truth'])")"
build/bin/echoloc relocate --map maps/environments/gallery.json --log data/datasets/gallery-scans.json --frame "$frame"
