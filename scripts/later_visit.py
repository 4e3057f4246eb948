#!/usr/bin/env python3
"""A later visit (scripts/track-report.sh): the map built from the first half of a log, the second
half tracked. The ground the first half saw is where its true path passed within 2 m.

  later_visit.py LOG             the share (%) of the second half's frames on that ground
  later_visit.py LOG TRACK LABEL one Markdown row scoring `echoloc track --frames H:...` there:
                                 frames on that ground, the share of them locked, false locks
                                 among them (> 1 m or 10 deg off), and the metres driven on
                                 that ground before the first locked frame
"""
import json
import math
import sys

RADIUS = 2.0  # metres


def main():
    truth = [f["truth"] for f in json.load(open(sys.argv[1]))["frames"]]
    half = len(truth) // 2
    cells = {}
    for t in truth[:half]:
        cells.setdefault((int(t[0] // RADIUS), int(t[1] // RADIUS)), []).append(t)

    def seen(t):
        cx, cy = int(t[0] // RADIUS), int(t[1] // RADIUS)
        return any(math.hypot(u[0] - t[0], u[1] - t[1]) < RADIUS for dx in (-1, 0, 1) for dy in (-1, 0, 1)
                   for u in cells.get((cx + dx, cy + dy), []))

    if len(sys.argv) == 2:
        print("%.0f" % (100 * sum(seen(t) for t in truth[half:]) / (len(truth) - half)))
        return
    rows = [json.loads(line) for line in open(sys.argv[2])]
    on = [r for r in rows if seen(truth[r["frame"]])]
    locked = [r for r in on if r["status"] == "locked"]

    def wrong(r):
        t = truth[r["frame"]]
        turn = abs((r["theta"] - t[2] + math.pi) % (2 * math.pi) - math.pi)
        return math.hypot(r["x"] - t[0], r["y"] - t[1]) > 1.0 or turn > math.radians(10)

    first_lock = next((r["frame"] for r in rows if r["status"] == "locked"), None)
    metres = 0.0  # driven on that ground before the first lock
    if first_lock is not None:
        for k in range(rows[0]["frame"], first_lock):
            if seen(truth[k]):
                metres += math.hypot(truth[k + 1][0] - truth[k][0], truth[k + 1][1] - truth[k][1])
    share = 100 * len(locked) / len(on) if on else 0.0
    after = "never" if first_lock is None else "%.1f m" % metres
    print("| %s | %d of %d | %.1f %% | %d | %s |" % (sys.argv[3], len(on), len(rows), share,
                                                   sum(map(wrong, locked)), after))


if __name__ == "__main__":
    main()
