#!/usr/bin/env python3
"""Writes the seeds of the relocate_scan fuzz target (tests/fuzz/relocate_scan_fuzz.cc) into
tests/data/fuzz/relocate_scan/: real museum scans and a 3-frame museum segment in the target's
byte encoding, a scan whose every range is equal, and a 48-sonar scan.
Run from the repository root: python3 tests/fuzz/make_relocate_seeds.py"""
import json
import math
import os
import struct

OUT = "tests/data/fuzz/relocate_scan"


def word(r):
    return 0xFFFF if r is None else min(0xEFFF, round(r * 0xF000 / 12.0))


def encode(frames, ring48=False):
    """frames: list of ((dx, dy, dtheta) odometry step, ranges)."""
    out = bytes([len(frames) - 1, 1 if ring48 else 0])
    for (dx, dy, dt), ranges in frames:
        step = [round(dx / 0.05), round(dy / 0.05), round(dt / (math.pi / 128))]
        out += struct.pack("<bbb", *[max(-128, min(127, v)) for v in step])
        out += b"".join(struct.pack("<H", word(r)) for r in ranges)
    return out


def step(a, b):
    """b relative to a, in a's frame (odometry poses x, y, theta)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (c * dx + s * dy, -s * dx + c * dy, b[2] - a[2])


def main():
    os.makedirs(OUT, exist_ok=True)
    scans = json.load(open("data/datasets/museum-scans.json"))["frames"]
    seeds = {f"museum-scan-{k}.bin": encode([((0, 0, 0), scans[k]["ranges"])]) for k in range(3)}
    drive = json.load(open("data/datasets/museum-drive.json"))["frames"][40:43]
    segment = [((0, 0, 0), drive[0]["ranges"])]
    segment += [(step(drive[k - 1]["odom"], drive[k]["odom"]), drive[k]["ranges"]) for k in (1, 2)]
    seeds["museum-segment-3.bin"] = encode(segment)
    seeds["every-range-equal.bin"] = encode([((0, 0, 0), [3.0] * 24)])
    seeds["ring-48.bin"] = encode([((0, 0, 0), [1.0 + 0.1 * i for i in range(48)])], ring48=True)
    for name, data in seeds.items():
        with open(os.path.join(OUT, name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
