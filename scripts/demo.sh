#!/usr/bin/env bash
# Set up, build, and relocate one shipped scan of the museum dataset (realistic simulated sonar
# in the MIT Compton Gallery map), printing the result and how it compares with the truth.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh > /dev/null
frame=${1:-3}
log=data/datasets/museum-scans.json
result=$(build/bin/echoloc relocate --map maps/environments/museum.json --log "$log" --frame "$frame")
echo "$result"
python3 - "$log" "$frame" "$result" <<'PY'
import json, math, sys
log, frame, result = json.load(open(sys.argv[1])), int(sys.argv[2]), json.loads(sys.argv[3])
x, y, th = log["frames"][frame]["truth"]
print(f"\nframe {frame}: truth x={x:.3f} y={y:.3f} theta={math.degrees(th):.1f} deg; "
      f"{len(result['solutions'])} solution(s) in {result['elapsed_ms']:.1f} ms")
for rank, s in enumerate(result["solutions"][:5], 1):
    err = math.hypot(s["x"] - x, s["y"] - y)
    dth = math.degrees(math.remainder(s["theta"] - th, 2 * math.pi))
    print(f"  #{rank}: x={s['x']:.3f} y={s['y']:.3f} theta={math.degrees(s['theta']):.1f} deg  "
          f"{s['matches']} matches, rms {s['rms']*100:.1f} cm  (off by {err*100:.1f} cm, {dth:+.1f} deg)")
PY

# The whole real Intel Research Lab drive (910 frames of pseudo-sonar from its laser) tracked
# and scored against its truth: every frame's pose and whether it is locked.
echo
build/bin/echoloc evaluate --track --map maps/real/intel_real.json --log data/real/intel-sonar.json --quiet
