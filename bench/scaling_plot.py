#!/usr/bin/env python3
"""Growth exponents and log-log plots from Google Benchmark JSON (medians of repetitions).

Usage: bench/scaling_plot.py OUT_DIR scaling_bench.json [splat_bench.json]
For each family (volume_size: time against n at 512^2; image_size: against the image side
at 128^3; brain_nonempty: against the non-empty voxels or cells of brainsmall) prints a
markdown table of median milliseconds per engine with the least-squares slope of log time
against log x (and the slope between the two largest x, where fixed costs weigh least), and
writes OUT_DIR/scaling_<family>.svg. Standard library only.
"""
import json
import math
import re
import sys

ENGINES = ["raycast REG", "raycast CF", "Gaussian, every splat", "Gaussian, sheet buffers",
           "coherent projection", "VolPack raw", "VolPack classified"]
COLOURS = ["#1b9e77", "#66a61e", "#d95f02", "#e6ab02", "#7570b3", "#e7298a", "#666666"]
FAMILIES = {
    "volume_size": ("n", "volume n (n^3 samples), 512^2", lambda a, c: a["n"]),
    "image_size": ("size", "image side (pixels), 128^3", lambda a, c: a["size"]),
    "brain_nonempty": ("nonempty", "non-empty voxels (cells for coherent projection)",
                       lambda a, c: c["nonempty"]),
}


labels = {}  # brain_nonempty: (engine, x) -> opacity threshold


def medians(paths):
    rows = {}
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        aggregated = any(b.get("run_type") == "aggregate" for b in data["benchmarks"])
        for b in data["benchmarks"]:
            if aggregated and b.get("aggregate_name") != "median":
                continue
            name = b["run_name"]
            family = name.split("/")[0]
            if family not in FAMILIES:
                continue
            args = {k: int(v) for k, v in re.findall(r"(\w+):(\d+)", name)}
            scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b["time_unit"]]
            x = FAMILIES[family][2](args, b)
            rows.setdefault(family, {}).setdefault(args["engine"], []).append((x, b["real_time"] * scale))
            labels.setdefault(family, {})[(args["engine"], x)] = args.get("threshold")
    return rows


def ms(v):
    return f"{v:.0f}" if v >= 100 else f"{v:.3g}"


def slope(points):
    xs = [math.log(x) for x, _ in points]
    ys = [math.log(y) for _, y in points]
    mx, my = sum(xs) / len(xs), sum(ys) / len(ys)
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx if sxx > 0 else float("nan")


def svg(family, series, path):
    w, h, left, right, top, bottom = 560, 340, 64, 190, 16, 44
    pts = [p for s in series.values() for p in s]
    x0, x1 = min(p[0] for p in pts), max(p[0] for p in pts)
    y0, y1 = min(p[1] for p in pts), max(p[1] for p in pts)
    lx0, lx1 = math.log10(x0) - 0.05, math.log10(x1) + 0.05
    ly0, ly1 = math.floor(math.log10(y0)), math.ceil(math.log10(y1))
    px = lambda x: left + (math.log10(x) - lx0) / (lx1 - lx0) * (w - left - right)
    py = lambda y: h - bottom - (math.log10(y) - ly0) / (ly1 - ly0) * (h - top - bottom)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="11">',
           f'<rect x="{left}" y="{top}" width="{w - left - right}" height="{h - top - bottom}" fill="none" stroke="#999"/>']
    for e in range(int(ly0), int(ly1) + 1):
        y = py(10 ** e)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{w - right}" y2="{y:.1f}" stroke="#ddd"/>')
        out.append(f'<text x="{left - 4}" y="{y + 4:.1f}" text-anchor="end">{10 ** e:g} ms</text>')
    xticks = sorted({p[0] for p in pts})
    if len(xticks) > 6:
        xticks = [m * 10 ** e for e in range(math.floor(lx0), math.ceil(lx1) + 1) for m in (1, 2, 5)
                  if lx0 <= math.log10(m * 10 ** e) <= lx1]
    for x in xticks:
        out.append(f'<text x="{px(x):.1f}" y="{h - bottom + 14}" text-anchor="middle">{x:g}</text>')
    out.append(f'<text x="{(left + w - right) / 2}" y="{h - 8}" text-anchor="middle">{FAMILIES[family][1]}</text>')
    for i, (engine, s) in enumerate(sorted(series.items())):
        s = sorted(s)
        c = COLOURS[engine % len(COLOURS)]
        d = " ".join(f"{px(x):.1f},{py(y):.1f}" for x, y in s)
        out.append(f'<polyline points="{d}" fill="none" stroke="{c}" stroke-width="1.5"/>')
        for x, y in s:
            out.append(f'<circle cx="{px(x):.1f}" cy="{py(y):.1f}" r="2.5" fill="{c}"/>')
        ly = top + 14 + 16 * i
        out.append(f'<line x1="{w - right + 10}" y1="{ly - 4}" x2="{w - right + 28}" y2="{ly - 4}" stroke="{c}" stroke-width="2"/>')
        out.append(f'<text x="{w - right + 32}" y="{ly}">{ENGINES[engine]} ({slope(s):.2f})</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    rows = medians(sys.argv[2:])
    for family, series in rows.items():
        xs = sorted({x for s in series.values() for x, _ in s})
        print(f"\n{family} (median ms; exponent = slope of log t against log {FAMILIES[family][0]})\n")
        if family == "brain_nonempty":
            ts = sorted({t for t in labels[family].values()})
            print("| engine | " + " | ".join(f"t = {t}" for t in ts) + " | exponent |")
            print("|---|" + "---:|" * (len(ts) + 1))
            for engine, s in sorted(series.items()):
                by_t = {labels[family][(engine, x)]: (x, y) for x, y in s}
                cells = " | ".join(f"{by_t[t][0] / 1e3:.0f} k: {by_t[t][1]:.0f} ms" for t in ts)
                print(f"| {ENGINES[engine]} | {cells} | {slope(s):.2f} |")
        else:
            print("| engine | " + " | ".join(f"{x:g}" for x in xs) + " | exponent | last step |")
            print("|---|" + "---:|" * (len(xs) + 2))
            for engine, s in sorted(series.items()):
                d = dict(s)
                cells = " | ".join(ms(d[x]) if x in d else "—" for x in xs)
                print(f"| {ENGINES[engine]} | {cells} | {slope(s):.2f} | {slope(sorted(s)[-2:]):.2f} |")
        svg(family, series, f"{sys.argv[1]}/scaling_{family}.svg")


if __name__ == "__main__":
    main()
