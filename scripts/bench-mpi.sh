#!/usr/bin/env bash
# Segments per second of `echoloc evaluate` (the search, --threads 1) in one process and as an
# MPI job of 2 ranks (mpirun on loopback), on the real Infinite Corridor at 20 frames; checks
# that both give the same results (times masked), prints the per-segment cost distribution and
# the scaling table that list scheduling of the measured costs gives for 1-64 ranks
# (scripts/mpi_schedule.py). A benchmark, not a test: on a shared machine wall times are noisy,
# so the load average is printed beside them (docs/mpi.md).
#   bash scripts/bench-mpi.sh [STRIDE [RANKS]]   # default 121 (16 segments), 2 ranks
# Environment: BUILD (default build), WINDOW (20), DEADLINE_MS (0: none; with a deadline the
# results depend on time, and the comparison is reported, not enforced).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${BUILD:-build}
stride=${1:-121}
ranks=${2:-2}
window=${WINDOW:-20}
deadline=${DEADLINE_MS:-0}
cmake --build "$build" -j"$(nproc)" --target echoloc >/dev/null
bin=$build/bin/echoloc
command -v mpirun >/dev/null || { echo "bench-mpi: mpirun not found (openmpi-bin)"; exit 1; }
if [ "$(id -u)" -eq 0 ]; then export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1; fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
args=(evaluate --map maps/real/infinite_corridor_real.json --log data/real/infinite_corridor-sonar.json
      --window "$window" --stride "$stride" --threads 1 --deadline-ms "$deadline" --json)
timed() {  # timed NAME COMMAND...: stdout to $tmp/NAME.json, wall seconds to $tmp/NAME.s
  local name=$1
  shift
  local start=$EPOCHREALTIME
  "$@" >"$tmp/$name.json"
  python3 -c "print($EPOCHREALTIME - $start)" >"$tmp/$name.s"
}
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
timed one "$bin" "${args[@]}"
echo "load average after 1 process: $(cut -d' ' -f1-3 /proc/loadavg)"
timed many mpirun --bind-to none --mca btl self,vader -n "$ranks" "$bin" "${args[@]}"
echo "load average after $ranks ranks: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$tmp" "$ranks" "$deadline" <<'PY'
import json, statistics, sys
tmp, ranks, deadline = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
def load(name):
    return json.load(open(f"{tmp}/{name}.json")), float(open(f"{tmp}/{name}.s").read())
def untimed(j):
    j = dict(j)
    for k in ("median_ms", "p95_ms", "median_cpu_ms", "total_cpu_ms", "index_build_ms"):
        j.pop(k, None)
    j["per_segment"] = [{k: v for k, v in s.items() if k not in ("elapsed_ms", "cpu_ms")} for s in j["per_segment"]]
    return j
(one, t1), (many, tp) = load("one"), load("many")
n = one["segments"]
same = untimed(one) == untimed(many)
print(f"\n{n} segments; results identical (times masked): {'yes' if same else 'NO'}")
print(f"1 process : {t1:7.1f} s wall, {n / t1:.3f} segments/s, CPU {one['total_cpu_ms'] / 1000:.1f} s")
print(f"{ranks} ranks   : {tp:7.1f} s wall, {n / tp:.3f} segments/s, CPU {many['total_cpu_ms'] / 1000:.1f} s (summed over ranks)")
print(f"speed-up  : {t1 / tp:.2f}x  (ideal for this job by list scheduling of the 1-process CPU costs: see below)")
cpu = sorted(s["cpu_ms"] for s in one["per_segment"])
wall = sorted(s["elapsed_ms"] for s in one["per_segment"])
q = lambda v, p: v[min(len(v) - 1, int(p * len(v)))]
print(f"per-segment CPU ms : min {cpu[0]:.0f}, median {statistics.median(cpu):.0f}, p90 {q(cpu, 0.9):.0f}, max {cpu[-1]:.0f}"
      f" (max/min {cpu[-1] / max(cpu[0], 1e-9):.1f}x)")
print(f"per-segment wall ms: min {wall[0]:.0f}, median {statistics.median(wall):.0f}, p90 {q(wall, 0.9):.0f}, max {wall[-1]:.0f}")
print("costs in log order (CPU ms): " + " ".join(f"{s['cpu_ms']:.0f}" for s in one["per_segment"]))
open(f"{tmp}/costs.txt", "w").write("\n".join(str(s["cpu_ms"]) for s in one["per_segment"]))
if not same and deadline == 0:
    sys.exit("bench-mpi: the MPI job's results differ from one process's")
PY
echo
echo "Simulated, this job's segments (1-process CPU costs):"
python3 scripts/mpi_schedule.py "$tmp/costs.txt" --ranks 1,2,4,8,16
echo
echo "Simulated, a 100x larger job in log order (each segment's cost 100 times in place: a finer stride):"
python3 scripts/mpi_schedule.py "$tmp/costs.txt" --ranks 1,2,8,16,32,64 --repeat 100 --order log
echo
echo "Simulated, the same 1600 segments shuffled (a manifest of many drives):"
python3 scripts/mpi_schedule.py "$tmp/costs.txt" --ranks 1,2,8,16,32,64 --repeat 100 --order shuffled
cp "$tmp/costs.txt" "$build/mpi-costs.txt"
echo "(per-segment CPU costs kept in $build/mpi-costs.txt)"
