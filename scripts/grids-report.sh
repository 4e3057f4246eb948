#!/bin/bash
# Regenerates docs/grid-relocation.md from the occupancy grids of ../shared/data/grids (made by
# other people's SLAM): each grid's extraction figures; then the real Intel and CSAIL grids placed
# in their log's frame by `echoloc align` against the laser-extracted map (checked against a dense
# fit of the log's laser points), moved there by `echoloc map move`, and the shipped pseudo-sonar
# relocated (windows of 10) and tracked (the whole drive) against them, beside the laser map and
# beside the same grid map without its free space. Takes about 7 minutes on one core.
#   scripts/grids-report.sh [build/bin/echoloc]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/bin/echoloc}
grids=${GRIDS:-../shared/data/grids}
[ -d "$grids" ] || { echo "grids-report: $grids not found (set GRIDS=...)" >&2; exit 1; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

json() { python3 -c "import json, sys; j = json.load(open(sys.argv[1])); print($2)" "$1"; }
strip_free() { python3 -c "
import json, sys
m = json.load(open(sys.argv[1])); del m['free_space']; json.dump(m, open(sys.argv[2], 'w'))" "$1" "$2"; }
segments() {  # map log stride -> "top-1 | best within 0.25 m / 10 deg | median CPU"
  "$bin" evaluate --map "$1" --log "$2" --window 10 --stride "$3" --threads 1 --json > "$tmp/e.json"
  json "$tmp/e.json" "'%d / %d | %d | %.2f s' % (j['top1'], j['segments'], sum(1 for s in j['per_segment'] if s['position_error'] < 0.25 and s['heading_error'] < 0.17453), j['median_cpu_ms'] / 1000)"
}
tracked() {  # map log -> "coverage | within 0.25 m / 10 deg | false-lock frames | CPU"
  "$bin" evaluate --track --map "$1" --log "$2" --threads 1 --json > "$tmp/t.json"
  json "$tmp/t.json" "'%.1f %% | %.1f %% | %d | %.0f s' % (100 * j['coverage'], 100 * j['within_0.25m_10deg'], j['false_locks'], j['cpu_ms'] / 1000)"
}

# Extraction of every grid, with the defaults and with shorter, less often seen walls accepted.
cpu() {  # runs "$@" with its stdout into $tmp/run.json; prints its CPU seconds (user + sys)
  local TIMEFORMAT='%U %S' t
  t=$( { time "$@" > "$tmp/run.json"; } 2>&1 )
  awk '{printf "%.2f", $1 + $2}' <<< "$t"
}
extraction=""
furniture=""
for pair in willow-2010-02-18:willow-2010-02-18/willow-2010-02-18-0.10.yaml willow-full:willow-full-0.05/willow-full-0.05.yaml \
            stata-basement:stata-basement/stata_basement.yaml intel:intel/intel.yaml; do
  name=${pair%%:*} yaml=$grids/${pair#*:}
  seconds=$(cpu "$bin" map extract --grid "$yaml" --out "$tmp/x.json")
  extraction+="| $name | $(json "$tmp/run.json" "'%d x %d, %g m | %d | %d | %d (%d, %d, %d, %d) | %.0f %% | ' % (j['grid'][0], j['grid'][1], j['resolution'], j['cells']['occupied'], j['scans'], j['features'], j['planes'], j['corners'], j['edges'], j['cylinders'], 100 * j['coverage'])")$seconds s | $(json "$tmp/run.json" "'%.0f MB' % j['peak_mb']") |
"
  seconds=$(cpu "$bin" map extract --grid "$yaml" --out "$tmp/x.json" --min-scans 2 --min-wall-length 0.2)
  furniture+="| $name | $(json "$tmp/run.json" "'%.0f %% | %d | ' % (100 * j['coverage'], j['features'])")$seconds s |
"
done

registration=""
relocation=""
tracking=""
for pair in intel:30 csail:20; do
  name=${pair%%:*} stride=${pair##*:}
  log=data/real/$name-sonar.json laser=maps/real/${name}_real.json raw=data/real/raw/$name-corrected.log.gz
  "$bin" map extract --grid "$grids/$name/$name.yaml" --out "$tmp/$name-grid.json" > "$tmp/extract.json"
  stated=$(json "$tmp/extract.json" "j['resolution']")
  # The dense fit with a free scale gives the resolution the data say; the map is rescaled by it
  # (about the image's corner, where the grid's own frame has its origin) before it is aligned.
  "$bin" align --map "$laser" --local "$tmp/$name-grid.json" --fit-grid "$grids/$name/$name.yaml" --fit-carmen "$raw" \
      > "$tmp/first.json"
  fitted=$(json "$tmp/first.json" "'%.5f' % j['dense_fit']['scaled']['resolution']")
  scale=$(python3 -c "print($fitted / $stated)")
  "$bin" map move --map "$tmp/$name-grid.json" --pose 0,0,0 --scale "$scale" --out "$tmp/$name-scaled.json" > /dev/null
  "$bin" align --map "$laser" --local "$tmp/$name-scaled.json" > "$tmp/align.json"
  pose=$(json "$tmp/align.json" "'%.6f,%.6f,%.6f' % tuple(j['solutions'][0][k] for k in ('x', 'y', 'theta'))")
  "$bin" map move --map "$tmp/$name-scaled.json" --pose="$pose" --out "$tmp/$name-moved.json" > /dev/null
  strip_free "$tmp/$name-moved.json" "$tmp/$name-bare.json"
  # The alignment at the stated resolution against the rigid dense fit, compared at the grid's centre.
  check=$(python3 - "$tmp/first.json" "$tmp/extract.json" <<'PY'
import json, math, sys
a = json.load(open(sys.argv[1])); e = json.load(open(sys.argv[2]))
s = a["solutions"][0]; d = a["dense_fit"]["rigid"]
c = (e["grid"][0] * e["resolution"] / 2, e["grid"][1] * e["resolution"] / 2)
def T(x, y, t): return (x + math.cos(t) * c[0] - math.sin(t) * c[1], y + math.sin(t) * c[0] + math.cos(t) * c[1])
p, q = T(s["x"], s["y"], s["theta"]), T(d["x"], d["y"], d["theta"])
print("%.3f m, %.2f deg" % (math.hypot(p[0] - q[0], p[1] - q[1]), abs(s["theta"] - d["theta"]) * 180 / math.pi))
PY
)
  truths=$(python3 - "$tmp/$name-moved.json" "$log" <<'PY'
import json, math, sys
m = json.load(open(sys.argv[1]))["free_space"]; (ox, oy, th), c, (w, h) = m["origin"], m["cell"], m["size"]
free = bytearray(w * h); k = 0
for s, n in m["runs"]:
    if s == 1: free[k:k + n] = b"\x01" * n
    k += n
far = 0.0; inside = 0
frames = json.load(open(sys.argv[2]))["frames"]
for f in frames:
    x, y = f["truth"][0] - ox, f["truth"][1] - oy
    gx, gy = (math.cos(th) * x + math.sin(th) * y) / c, (-math.sin(th) * x + math.cos(th) * y) / c
    i, j = int(math.floor(gx)), int(math.floor(gy))
    if 0 <= i < w and 0 <= j < h and free[j * w + i]: inside += 1; continue
    R = int(2.0 / c)
    far = max(far, min((math.hypot(a + 0.5 - gx, b + 0.5 - gy) * c for b in range(max(0, j - R), min(h, j + R + 1))
                        for a in range(max(0, i - R), min(w, i + R + 1)) if free[b * w + a]), default=float("inf")))
print("%.1f %% in a free cell" % (100 * inside / len(frames)) + (", the rest within %.2f m of one" % far if inside < len(frames) else ""))
PY
)
  # How rigidly the grid overlays the log's own map: each wall of the laser map over 1.5 m long
  # against the grid map's wall nearest to its midpoint (within 1 m, directions within 20 deg).
  bends=$(python3 - "$laser" "$tmp/$name-moved.json" <<'PY'
import json, math, sys
def walls(p):
    out = []
    for f in json.load(open(p))["features"]:
        if f["type"] == "plane":
            (ax, ay), (bx, by) = f["a"], f["b"]
            out.append(((ax + bx) / 2, (ay + by) / 2, math.hypot(bx - ax, by - ay), math.atan2(by - ay, bx - ax) % math.pi))
    return out
def seg_dist(x, y, w):
    return math.hypot(x - w[0], y - w[1]) - w[2] / 2
laser, grid = walls(sys.argv[1]), walls(sys.argv[2])
d = []
for x, y, L, t in laser:
    if L < 1.5: continue
    best = None
    for g in grid:
        dt = abs((g[3] - t + math.pi / 2) % math.pi - math.pi / 2)
        if dt < math.radians(20) and seg_dist(x, y, g) < 1.0 and (best is None or seg_dist(x, y, g) < best[0]): best = (seg_dist(x, y, g), dt)
    if best: d.append(math.degrees(best[1]))
d.sort()
q = lambda p: d[min(len(d) - 1, int(p * len(d)))]
print("%d walls: median %.1f deg, 90 %% %.1f deg, %d over 5 deg" % (len(d), q(0.5), q(0.9), sum(x > 5 for x in d)))
PY
)
  registration+="| $name | $stated m | $fitted m | $(json "$tmp/align.json" "'%d, %.3f m' % (j['solutions'][0]['matches'], j['solutions'][0]['rms'])") | ($pose) | $check | $bends | $truths |
"
  relocation+="| $name, the laser map ($laser) | $(segments "$laser" "$log" "$stride") |
| $name, the grid's map moved into the log frame | $(segments "$tmp/$name-moved.json" "$log" "$stride") |
| $name, the same without its free space | $(segments "$tmp/$name-bare.json" "$log" "$stride") |
"
  tracking+="| $name, the laser map | $(tracked "$laser" "$log") |
| $name, the grid's map | $(tracked "$tmp/$name-moved.json" "$log") |
| $name, the same without its free space | $(tracked "$tmp/$name-bare.json" "$log") |
"
done

cat > docs/grid-relocation.md <<DOC
# Occupancy grids made by other people's SLAM: extraction, registration, relocation

Made by \`scripts/grids-report.sh\` (do not edit by hand; the design is argued in docs/grids.md).
The Intel and CSAIL grids of ../shared/data/grids come without an origin and with an assumed
0.05 m resolution. Each is extracted (\`echoloc map extract --grid\`), rescaled by the
resolution a dense fit of the log's laser points finds (\`align --fit-grid G --fit-carmen L\`, its \`scaled\` fit), aligned with the map the
log's own laser gives (\`echoloc align --map maps/real/NAME_real.json --local GRIDMAP\`) and moved
there (\`echoloc map move --pose X,Y,THETA [--scale S]\`). The map keeps the grid's cells as its free
space (docs/FORMATS.md, \`free_space\`).

## Extraction

\`echoloc map extract --grid G.yaml --out M.json\`: CPU time, peak resident memory (\`peak_mb\`),
coverage the share of occupied cells beside a free cell within one cell of a plane or a
cylinder's circle (docs/grids.md).

| grid | cells, resolution | occupied | laser poses | features (planes, corners, edges, cylinders) | coverage | CPU | peak |
| --- | --- | --- | --- | --- | --- | --- | --- |
$extraction
The same with shorter and less often seen walls accepted (\`--min-scans 2 --min-wall-length 0.2\`):

| grid | coverage | features | CPU |
| --- | --- | --- | --- |
$furniture
## Registration

The alignment is checked, at the stated resolution, against the rigid dense fit, at the grid's
centre. The next column says how rigidly the grid overlays the log's own laser map once placed:
the angle between each long wall of the laser map and the grid map's wall nearest to it (another
SLAM's drawing of the building is not the corrected log's everywhere). The last column is where
the log's true poses stand on the moved map's free space (the search tries no pose more than
0.5 m from a free cell, maps/feature_map.h's kGroundMargin).

| grid | stated | from the data | matched features, rms | pose (x, y, theta) | alignment vs dense fit | the laser map's walls against the grid's | the log's true poses |
| --- | --- | --- | --- | --- | --- | --- | --- |
$registration
## Relocation: windows of 10 frames

\`echoloc evaluate --map MAP --log data/real/NAME-sonar.json --window 10 --stride S --threads 1 --json\`
(Intel S = 30, CSAIL S = 20); top-1 within 0.10 m / 5 deg.

| map | top-1 | best within 0.25 m / 10 deg | median CPU per segment |
| --- | --- | --- | --- |
$relocation
## Tracking the whole drive

\`echoloc evaluate --track --map MAP --log data/real/NAME-sonar.json --threads 1 --json\`.

| map | coverage | locked within 0.25 m / 10 deg | false-lock frames | CPU |
| --- | --- | --- | --- | --- |
$tracking
DOC
echo "wrote docs/grid-relocation.md"
