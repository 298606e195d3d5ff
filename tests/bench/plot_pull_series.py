#!/usr/bin/env python3
"""Pull force against clamp displacement from `rhizo-demo --reference --series` CSV files, as one
SVG (no dependencies). Usage: plot_pull_series.py out.svg label=file.csv [label=file.csv ...]"""
import csv
import sys

W, H, L, R, T, B = 720, 420, 70, 180, 20, 50  # canvas and margins [px]
COLOURS = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return [(1e3 * float(r["displacement_m"]), float(r["force_n_per_m"])) for r in rows]


def main():
    out, specs = sys.argv[1], [a.split("=", 1) for a in sys.argv[2:]]
    series = [(label, read(path)) for label, path in specs]
    xs = [x for _, s in series for x, _ in s]
    ys = [y for _, s in series for _, y in s]
    x0, x1 = 0.0, max(xs)
    y1 = max(ys) * 1.05
    y0 = max(min(0.0, min(ys)), -0.5 * y1)  # the compressive start is clipped at −y1/2
    ys_clipped = min(ys) < y0
    px = lambda x: L + (W - L - R) * (x - x0) / (x1 - x0)
    py = lambda y: H - B - (H - T - B) * (y - y0) / (y1 - y0)
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<line x1="{L}" y1="{py(0)}" x2="{W - R}" y2="{py(0)}" stroke="#999"/>',
           f'<line x1="{L}" y1="{T}" x2="{L}" y2="{H - B}" stroke="black"/>',
           f'<line x1="{L}" y1="{H - B}" x2="{W - R}" y2="{H - B}" stroke="black"/>',
           f'<text x="{(L + W - R) / 2}" y="{H - 12}" text-anchor="middle">clamp displacement [mm]</text>',
           f'<text x="16" y="{(T + H - B) / 2}" transform="rotate(-90 16 {(T + H - B) / 2})" text-anchor="middle">pull force [N/m]</text>']
    for k in range(0, int(x1) + 1):
        svg.append(f'<text x="{px(k)}" y="{H - B + 16}" text-anchor="middle">{k}</text>')
    step = 500 if y1 - y0 > 2000 else 100
    v = step * int(y0 / step)
    while v <= y1:
        svg.append(f'<text x="{L - 6}" y="{py(v) + 4}" text-anchor="end">{v}</text>')
        v += step
    for n, (label, s) in enumerate(series):
        c = COLOURS[n % len(COLOURS)]
        pts = " ".join(f"{px(x):.1f},{py(max(y, y0)):.1f}" for x, y in s)
        svg.append(f'<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="1.5"/>')
        svg.append(f'<line x1="{W - R + 10}" y1="{T + 10 + 18 * n}" x2="{W - R + 30}" y2="{T + 10 + 18 * n}" stroke="{c}" stroke-width="2"/>')
        svg.append(f'<text x="{W - R + 36}" y="{T + 14 + 18 * n}">{label}</text>')
    if ys_clipped:
        svg.append(f'<text x="{L + 6}" y="{H - B - 6}" fill="#666">below {y0:.0f} N/m: clipped (down to {min(ys):.0f})</text>')
    svg.append("</svg>")
    with open(out, "w") as f:
        f.write("\n".join(svg) + "\n")


if __name__ == "__main__":
    main()
