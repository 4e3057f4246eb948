#!/usr/bin/env python3
"""What P ranks would give on a batch whose per-segment costs were measured (docs/mpi.md).

A list-scheduling simulation of cli/distribute.cc's hand-out: segments in log order, each given
to the first rank that is free (rank 0 works too), each hand-out costing `--overhead-ms` (a
request and a reply); against it, fixed blocks (rank r gets the r-th contiguous n/P segments).
Reads the per-segment costs as one number per line (milliseconds) or from an evaluate --json
file ("per_segment"[].cpu_ms), prints a Markdown table. No third-party modules.

  python3 scripts/mpi_schedule.py costs.txt [--ranks 1,2,8,16,32,64] [--repeat N] [--seed S]

--repeat N makes a larger job of N x the measured segments: --order log repeats each in place
(a drive at an N times finer stride, neighbouring segments costing alike: the case that hurts
fixed blocks), --order shuffled in a seeded random order (a manifest of many drives).
"""
import argparse
import heapq
import json
import random
import statistics


def dynamic(costs, ranks, overhead):
    free = [(0.0, r) for r in range(ranks)]  # (time free, rank)
    heapq.heapify(free)
    end = 0.0
    for c in costs:
        t, r = heapq.heappop(free)
        t += overhead + c
        end = max(end, t)
        heapq.heappush(free, (t, r))
    return end


def blocks(costs, ranks):
    n = len(costs)
    return max(sum(costs[r * n // ranks:(r + 1) * n // ranks]) for r in range(ranks))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("costs")
    ap.add_argument("--ranks", default="1,2,8,16,32,64")
    ap.add_argument("--repeat", type=int, default=1)
    ap.add_argument("--order", choices=("log", "shuffled"), default="log")
    ap.add_argument("--seed", type=int, default=30)
    ap.add_argument("--overhead-ms", type=float, default=1.0)
    a = ap.parse_args()
    text = open(a.costs).read()
    try:
        costs = [s["cpu_ms"] for s in json.loads(text)["per_segment"]]
    except (ValueError, KeyError, TypeError):
        costs = [float(x) for x in text.split()]
    if a.repeat > 1 and a.order == "log":
        costs = [c for c in costs for _ in range(a.repeat)]
    elif a.repeat > 1:
        costs = costs * a.repeat
        random.Random(a.seed).shuffle(costs)
    total = sum(costs)
    print(f"{len(costs)} segments, {total / 1000:.1f} s of work; one segment {min(costs):.0f}-{max(costs):.0f} ms, "
          f"median {statistics.median(costs):.0f} ms; hand-out overhead {a.overhead_ms:g} ms a segment\n")
    print("| ranks | dynamic: time (s) | speed-up | efficiency | fixed blocks: time (s) | speed-up |")
    print("| ---: | ---: | ---: | ---: | ---: | ---: |")
    for p in (int(x) for x in a.ranks.split(",")):
        d, b = dynamic(costs, p, a.overhead_ms), blocks(costs, p)
        print(f"| {p} | {d / 1000:.1f} | {total / d:.2f} | {100 * total / d / p:.0f} % | {b / 1000:.1f} | {total / b:.2f} |")


if __name__ == "__main__":
    main()
