#!/usr/bin/env bash
# Search-based relocation against the Monte Carlo localization baseline on the shipped drives:
# `echoloc evaluate` with --method search and --method mcl (fixed sizes, and KLD-sampling) on
# windows of W frames, then one Markdown table of top-1 success and CPU time (process CPU, all
# threads; per-map precomputation excluded for both). The raw JSON lines go to build/compare-mcl.jsonl.
#   bash scripts/compare-mcl.sh                         # the full matrix (about an hour on 2 cores)
#   ENVS="building1" WINDOWS="20" bash scripts/compare-mcl.sh
#   ENVS="infinite_corridor_real csail_real" bash scripts/compare-mcl.sh   # the real logs
# ENVS, WINDOWS, PARTICLES and KLD_PARTICLES (empty: no KLD runs) override the matrix;
# DEADLINES="25 100 400" adds the search stopped after that many ms per segment
# (`--deadline-ms`, wall time): its success rate against CPU at smaller budgets, as MCL's
# columns show it for fewer particles (budgets are wall time, so these vary with the machine);
# ECHOLOC=path picks the executable (default build/bin/echoloc). Both methods run on one thread
# (MCL weighs its particles on one by default); SEARCH_THREADS=0 gives the search every core
# (the same results, sooner, for some more CPU).
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${ECHOLOC:-build/bin/echoloc}
envs=${ENVS:-"building1 building5 infinite_corridor infinite_corridor_real"}
windows=${WINDOWS:-"1 10 20 40"}
particles=${PARTICLES:-"1000 10000 50000"}
kld=${KLD_PARTICLES-"50000"}
deadlines=${DEADLINES:-}
search_threads=${SEARCH_THREADS:-1}
out=${OUT:-build/compare-mcl.jsonl}
mkdir -p "$(dirname "$out")"
: > "$out"
for env in $envs; do
  case $env in
    *_real) map=maps/real/$env.json log=data/real/${env%_real}-sonar.json ;;  # real laser logs, pseudo-sonar
    *) map=maps/environments/$env.json log=data/datasets/$env-drive.json ;;
  esac
  case $env in  # about 16 segments per drive
    building1|building5) stride=25 ;;
    infinite_corridor) stride=100 ;;
    *) frames=$(python3 -c "import json,sys; print(len(json.load(open(sys.argv[1]))['frames']))" "$log")
       stride=$(( frames / 16 > 1 ? frames / 16 : 1 )) ;;
  esac
  for w in $windows; do
    run() {  # label key value args...: the run's label and its particles or deadline_ms
      local label=$1 key=$2 value=$3
      shift 3
      local r
      r=$("$bin" evaluate --map "$map" --log "$log" --window "$w" --stride "$stride" --json "$@")
      echo "{\"env\": \"$env\", \"window\": $w, \"method\": \"$label\", \"$key\": $value, \"r\": $r}" >> "$out"
    }
    run search particles 0 --threads "$search_threads"
    for d in $deadlines; do run search deadline_ms "$d" --threads "$search_threads" --deadline-ms "$d"; done
    for n in $particles; do run mcl particles "$n" --method mcl --particles "$n"; done
    if [ "$w" -gt 1 ]; then
      for n in $kld; do run mcl-kld particles "$n" --method mcl --particles "$n" --mcl-kld; done
    fi
  done
done
python3 - "$out" <<'EOF'
import json, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
key = lambda d: (d["method"], d.get("particles", 0), d.get("deadline_ms", 0))
cols = []
for d in rows:
    if key(d) != ("search", 0, 0) and key(d) not in cols:
        cols.append(key(d))
name = lambda m, n, t: ("search <= %g ms" % t if m == "search" else
                        "MCL %dk" % (n // 1000) if m == "mcl" else "KLD-MCL <= %dk" % (n // 1000))
print("| drive | window | search | " + " | ".join(name(*c) for c in cols) + " |")
print("| --- | --- | --- | " + " | ".join("---" for _ in cols) + " |")
cell = lambda r: "%d/%d, %.2f s" % (r["top1"], r["segments"], r["total_cpu_ms"] / 1000.0)
groups = {}
for d in rows:
    groups.setdefault((d["env"], d["window"]), {})[key(d)] = d["r"]
for (env, w), g in groups.items():
    s = g.get(("search", 0, 0))
    line = "| %s | %d | %s | " % (env, w, cell(s) if s else "-")
    line += " | ".join(cell(g[c]) if c in g else "-" for c in cols)
    print(line + " |")
print("\nEach cell: top-1 successes (within 0.10 m and 5 deg) / segments, total CPU time.")
if any(c[2] for c in cols):
    print("search <= T ms: each segment's search stopped after T ms of wall time (--deadline-ms).")
EOF
