#!/usr/bin/env python3
"""Tables and the scaling plot from the benchmark suite's JSON (tests/bench, scripts/bench.sh).

    python3 scripts/bench_report.py build/bench.json [--table docs/benchmarks.md] [--svg docs/scaling.svg]

Prints Markdown tables (single scans, segments, scaling against features and against sonars,
MCL, anything else); --table also writes them to a file, --svg draws median time per scan
against the number of map features, log-log, for the synthetic corridors and grids of rooms
(only if the JSON has them). Standard library only: the SVG is written by hand.
"""
import argparse
import json
import math
import sys


def runs(path):
    with open(path) as f:
        data = json.load(f)
    out = []
    for b in data.get("benchmarks", []):
        if b.get("run_type", "iteration") != "iteration" or b.get("error_occurred"):
            continue
        parts = [p for p in b.get("run_name", b["name"]).split("/") if ":" not in p]
        out.append((parts, b))
    return data.get("context", {}), out


def num(v, digits=1):
    if v is None:
        return "-"
    if abs(v) >= 100:
        return "%.0f" % v
    if 0 < abs(v) < 1 and digits < 2:
        return "%.2f" % v
    return ("%%.%df" % digits) % v


def table(header, rows):
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join(" --- " for _ in header) + "|"]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def report(context, results):
    out = []
    host = context.get("host_name", "?")
    out.append("Measured on %s (%s CPUs), %s.\n" % (host, context.get("num_cpus", "?"), context.get("date", "?")))
    used = set()

    def pick(prefixes):
        sel = [(p, b) for p, b in results if any(p[0].startswith(x) for x in prefixes)]
        for p, b in sel:
            used.add(id(b))
        return sel

    single = pick(["BM_SingleScan", "environment_scans"])
    if single:
        rows = []
        for p, b in single:
            name = p[1] if p[0] == "environment_scans" else p[0].replace("BM_SingleScan_", "")
            rows.append([name, num(b.get("features"), 0), num(b.get("median_cpu_ms")), num(b.get("p95_cpu_ms")), num(b.get("median_ms")),
                         num(b.get("build_cpu_ms")), num(b.get("index_MiB"), 2), num(b.get("peak_MiB"), 2)])
        out.append("### Single-scan relocation (24-sonar B21 ring, ideal sonar, 30 scans per map)\n")
        out.append(table(["map", "features", "median CPU ms", "p95 CPU ms", "median wall ms", "index build CPU ms", "index MiB", "peak MiB per scan"], rows))

    segs = pick(["BM_Segment"])
    if segs:
        rows = [[p[0].replace("BM_Segment_", ""), p[1], num(b.get("features"), 0), num(b.get("returns"), 0),
                 num(b.get("median_cpu_ms")), num(b.get("p95_cpu_ms")), num(b.get("median_ms")), num(b.get("peak_MiB"), 2)] for p, b in segs]
        out.append("### Segment relocation (realistic sonar drives, 8 segments each)\n")
        out.append(table(["drive", "window", "features", "returns", "median CPU ms", "p95 CPU ms", "median wall ms", "peak MiB"], rows))

    maps = pick(["BM_LocalMap"])
    if maps:
        rows = [[p[0].replace("BM_LocalMap_", ""), p[1], num(b.get("local_features")), num(b.get("median_cpu_ms"), 2),
                 num(b.get("p95_cpu_ms"), 2), num(b.get("peak_MiB"), 2)] for p, b in maps]
        out.append("### Local maps alone (the segments above: their returns fused into features)\n")
        out.append(table(["drive", "window", "local features (mean)", "median CPU ms", "p95 CPU ms", "peak MiB"], rows))

    feats = pick(["BM_Scaling_Corridor", "BM_Scaling_RoomGrid"])
    if feats:
        rows = []
        for p, b in feats:
            kind = "corridor" if "Corridor" in p[0] else "%sx%s rooms" % (p[1], p[1])
            rows.append([kind, num(b.get("features"), 0), num(b.get("median_cpu_ms")), num(b.get("p95_cpu_ms")),
                         num(b.get("build_cpu_ms")), num(b.get("index_MiB"), 2), num(b.get("peak_MiB"), 2)])
        out.append("### Cost against map features (single scans, 24 sonars)\n")
        out.append(table(["map", "features", "median CPU ms", "p95 CPU ms", "index build CPU ms", "index MiB", "peak MiB"], rows))

    rets = pick(["BM_Scaling_Returns"])
    if rets:
        rows = [[p[0].replace("BM_Scaling_Returns", ""), p[1], num(b.get("returns")), num(b.get("median_cpu_ms")), num(b.get("p95_cpu_ms"))]
                for p, b in rets]
        out.append("### Cost against sonars per scan\n")
        out.append("(Scans with fewer returns than N = 6 are answered at once, without a search.)\n")
        out.append(table(["map", "sonars", "returns (mean)", "median CPU ms", "p95 CPU ms"], rows))

    mcl = pick(["BM_Mcl"])
    if mcl:
        rows = []
        for p, b in mcl:
            if p[0] == "BM_MclTable":
                rows.append([p[1], "expected-range table", "-", num(b.get("cpu_time")), num(b.get("table_MiB"), 1), "-"])
            else:
                rate = b.get("items_per_second")
                rows.append([p[1], "10-frame window", p[2], num(b.get("cpu_time")), "-",
                             "%.2g" % rate if rate else "-"])
        out.append("### Monte Carlo localization (baseline)\n")
        out.append(table(["map", "what", "particles", "CPU ms", "MiB", "particle updates / CPU s"], rows))

    rest = [(p, b) for p, b in results if id(b) not in used]
    standard = {"name", "family_index", "per_family_instance_index", "run_name", "run_type", "repetitions",
                "repetition_index", "threads", "iterations", "real_time", "cpu_time", "time_unit", "label",
                "error_occurred", "error_message", "aggregate_name", "aggregate_unit"}
    if rest:
        rows = [["/".join(p), num(b.get("real_time")), num(b.get("cpu_time")), b.get("time_unit", "")] +
                ["%s=%s" % (k, num(v, 2)) for k, v in sorted(b.items()) if k not in standard and isinstance(v, (int, float))]
                for p, b in rest]
        width = max(len(r) for r in rows)
        rows = [r + [""] * (width - len(r)) for r in rows]
        out.append("### Other benchmarks\n")
        out.append(table(["benchmark", "wall", "CPU (main thread)", "unit"] + ["counter"] * (width - 4), rows))
    return "\n".join(out)


def svg(results, path):
    series = {"corridors": [], "grids of rooms": []}
    for p, b in results:
        if p[0] == "BM_Scaling_Corridor" and b.get("median_cpu_ms"):
            series["corridors"].append((b["features"], b["median_cpu_ms"], b.get("p95_cpu_ms")))
        if p[0] == "BM_Scaling_RoomGrid" and b.get("median_cpu_ms"):
            series["grids of rooms"].append((b["features"], b["median_cpu_ms"], b.get("p95_cpu_ms")))
    points = [pt for s in series.values() for pt in s]
    if len(points) < 2:
        return False
    W, H, L, R, T, B = 640, 420, 70, 20, 30, 60
    xs = [math.log10(x) for x, _, _ in points]
    ys = [math.log10(y) for _, y, p in points] + [math.log10(p) for _, _, p in points if p]
    x0, x1 = math.floor(min(xs)), math.ceil(max(xs))
    y0, y1 = math.floor(min(ys)), math.ceil(max(ys))
    X = lambda v: L + (math.log10(v) - x0) / (x1 - x0) * (W - L - R)
    Y = lambda v: H - B - (math.log10(v) - y0) / (y1 - y0) * (H - T - B)
    e = ['<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d" viewBox="0 0 %d %d" font-family="sans-serif" font-size="12">' % (W, H, W, H),
         '<rect width="100%" height="100%" fill="white"/>']
    for d in range(x0, x1 + 1):
        for m in (1, 2, 5):
            v = m * 10 ** d
            if d == x1 and m > 1:
                continue
            e.append('<line x1="%.1f" y1="%d" x2="%.1f" y2="%d" stroke="#ddd"/>' % (X(v), T, X(v), H - B))
            e.append('<text x="%.1f" y="%d" text-anchor="middle">%g</text>' % (X(v), H - B + 16, v))
    for d in range(y0, y1 + 1):
        for m in (1, 2, 5):
            v = m * 10 ** d
            if d == y1 and m > 1:
                continue
            e.append('<line x1="%d" y1="%.1f" x2="%d" y2="%.1f" stroke="#ddd"/>' % (L, Y(v), W - R, Y(v)))
            e.append('<text x="%d" y="%.1f" text-anchor="end">%g</text>' % (L - 6, Y(v) + 4, v))
    e.append('<rect x="%d" y="%d" width="%d" height="%d" fill="none" stroke="black"/>' % (L, T, W - L - R, H - T - B))
    e.append('<text x="%d" y="%d" text-anchor="middle">map features</text>' % ((L + W - R) // 2, H - 20))
    e.append('<text x="16" y="%d" text-anchor="middle" transform="rotate(-90 16 %d)">CPU ms per scan (median; p95 dotted)</text>' % ((T + H - B) // 2, (T + H - B) // 2))
    e.append('<text x="%d" y="18" text-anchor="middle">Single-scan relocation cost, 24 sonars</text>' % ((L + W - R) // 2))
    colours = {"corridors": "#1f77b4", "grids of rooms": "#d62728"}
    legend_y = T + 16
    for name, pts in series.items():
        pts.sort()
        if not pts:
            continue
        c = colours[name]
        e.append('<polyline fill="none" stroke="%s" stroke-width="2" points="%s"/>' % (c, " ".join("%.1f,%.1f" % (X(x), Y(y)) for x, y, _ in pts)))
        p95 = [(x, p) for x, _, p in pts if p]
        if len(p95) > 1:
            e.append('<polyline fill="none" stroke="%s" stroke-dasharray="3,3" points="%s"/>' % (c, " ".join("%.1f,%.1f" % (X(x), Y(p)) for x, p in p95)))
        for x, y, _ in pts:
            e.append('<circle cx="%.1f" cy="%.1f" r="3.5" fill="%s"/>' % (X(x), Y(y), c))
        # Least-squares slope in log-log: cost ~ features^k.
        lx = [math.log10(x) for x, _, _ in pts]
        ly = [math.log10(y) for _, y, _ in pts]
        k = float("nan")
        if len(pts) > 1:
            mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
            den = sum((a - mx) ** 2 for a in lx)
            k = sum((a - mx) * (b - my) for a, b in zip(lx, ly)) / den if den else float("nan")
        e.append('<line x1="%d" y1="%d" x2="%d" y2="%d" stroke="%s" stroke-width="2"/>' % (L + 12, legend_y - 4, L + 36, legend_y - 4, c))
        e.append('<text x="%d" y="%d">%s (median ~ features^%.2f)</text>' % (L + 42, legend_y, name, k))
        legend_y += 18
    e.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(e) + "\n")
    return True


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("json")
    ap.add_argument("--table")
    ap.add_argument("--svg")
    a = ap.parse_args()
    context, results = runs(a.json)
    text = report(context, results)
    sys.stdout.write(text)
    if a.table:
        with open(a.table, "w") as f:
            f.write("# Benchmarks\n\nMade by `bash scripts/bench.sh` (tests/bench); regenerate rather than edit.\n\n" + text)
    if a.svg and svg(results, a.svg):
        sys.stderr.write("wrote %s\n" % a.svg)


if __name__ == "__main__":
    main()
