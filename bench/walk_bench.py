#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Base against interp (with the reprojection fast path) over a walkthrough, side by side.

Runs `irt walk SCENE --mode interp --verify` once per epsilon: every frame is rendered by
the interpolant renderer and then by the base tracer in the same process, so each frame's
ratio compares runs made seconds apart on the same machine. Prints Markdown for
bench/RESULTS.md (speed-up on frame 1 and over frames 2..N, pixels per path, Table I,
the time split and the shaft-culling counts) and writes a per-frame timing plot
(bench/walk/walk_timing.svg, like the paper's Fig. 24; PNG through matplotlib when it is
installed).

Usage: bench/walk_bench.py [--scene scenes/museum.json] [--size 1200x900]
                           [--epsilon 0.1 0.5] [--frames N] [--min-pixels N]
                           [--irt build/app/irt]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def walk(irt, scene, size, eps, frames, tmp, extra=()):
    stats = os.path.join(tmp, f"walk-{eps}.json")
    cmd = [irt, "walk", scene, "--mode", "interp", "--epsilon", str(eps), "--verify",
           "--size", size, "--stats", stats, "-q", *extra]
    if frames:
        cmd += ["--frames", str(frames)]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        sys.exit(r.stderr)
    with open(stats) as f:
        d = json.load(f)
    d["stderr"] = r.stderr
    return d


def svg_plot(series, path, title):
    """A minimal line plot: series = [(label, colour, [y...])], y in ms per frame."""
    w, h, ml, mr, mt, mb = 720, 360, 60, 20, 30, 40
    n = max(len(s[2]) for s in series)
    ymax = max(max(s[2]) for s in series) * 1.05
    def x(i):
        return ml + (w - ml - mr) * (i / max(1, n - 1))
    def y(v):
        return h - mb - (h - mt - mb) * (v / ymax)
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" font-family="sans-serif" font-size="12">',
           f'<rect width="{w}" height="{h}" fill="white"/>',
           f'<text x="{w / 2}" y="18" text-anchor="middle">{title}</text>',
           f'<line x1="{ml}" y1="{h - mb}" x2="{w - mr}" y2="{h - mb}" stroke="black"/>',
           f'<line x1="{ml}" y1="{mt}" x2="{ml}" y2="{h - mb}" stroke="black"/>']
    for k in range(6):
        v = ymax * k / 5
        out.append(f'<text x="{ml - 5}" y="{y(v) + 4:.1f}" text-anchor="end">{v:.0f}</text>')
        out.append(f'<line x1="{ml}" y1="{y(v):.1f}" x2="{w - mr}" y2="{y(v):.1f}" stroke="#ddd"/>')
    for f in range(0, n, 10):
        out.append(f'<text x="{x(f):.1f}" y="{h - mb + 16}" text-anchor="middle">{f + 1}</text>')
    out.append(f'<text x="{w / 2}" y="{h - 6}" text-anchor="middle">frame</text>')
    out.append(f'<text x="14" y="{h / 2}" transform="rotate(-90 14 {h / 2})" text-anchor="middle">ms per frame</text>')
    for k, (label, colour, ys) in enumerate(series):
        pts = " ".join(f"{x(i):.1f},{y(v):.1f}" for i, v in enumerate(ys))
        out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" stroke-width="2"/>')
        out.append(f'<text x="{w - mr - 150}" y="{mt + 16 * (k + 1)}" fill="{colour}">{label}</text>')
    out.append("</svg>")
    with open(path, "w") as f:
        f.write("\n".join(out) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/museum.json")
    ap.add_argument("--size", default="1200x900")
    ap.add_argument("--epsilon", type=float, nargs="+", default=[0.1, 0.5])
    ap.add_argument("--frames", type=int, default=0)
    ap.add_argument("--min-pixels", type=float, default=None,
                    help="the cost model's threshold (default: irt's)")
    ap.add_argument("--irt", default=os.path.join(ROOT, "build/app/irt"))
    ap.add_argument("--plot-dir", default=os.path.join(ROOT, "bench/walk"))
    args = ap.parse_args()
    os.makedirs(args.plot_dir, exist_ok=True)
    runs = {}
    with tempfile.TemporaryDirectory() as tmp:
        for eps in args.epsilon:
            extra = ["--min-pixels", str(args.min_pixels)] if args.min_pixels is not None else []
            runs[eps] = walk(args.irt, args.scene, args.size, eps, args.frames, tmp, extra)

    first = runs[args.epsilon[0]]
    n = len(first["frames"])
    print(f"Scene `{args.scene}` at {args.size}, path `{first['path']}`, {n} frames, "
          f"{first['threads']} threads, fast path: {first['fast_path']}, "
          f"min pixels {first.get('min_pixels', '?')}.\n")
    print("| measure | " + " | ".join(f"ε = {e}" for e in args.epsilon) + " |")
    print("| --- |" + " --- |" * len(args.epsilon))
    def row(label, f):
        print(f"| {label} | " + " | ".join(f(runs[e]) for e in args.epsilon) + " |")
    def frames(r, lo, hi):
        return r["frames"][lo:hi]
    def ratio(r, lo, hi):
        fr = frames(r, lo, hi)
        return sum(f["verify"]["base_wall_ms"] for f in fr) / sum(f["wall_ms"] for f in fr)
    row("violations over all frames (pixels)", lambda r: f"{sum(f['verify']['violations'] for f in r['frames'])} "
        f"({sum(f['verify']['violating_pixels'] for f in r['frames'])})")
    row("largest error / bound", lambda r: f"{max(float(f['verify']['max_ratio']) for f in r['frames']):.4f}")
    row("frame 1: interp s / base s", lambda r: f"{r['frames'][0]['wall_ms'] / 1e3:.3f} / "
        f"{r['frames'][0]['verify']['base_wall_ms'] / 1e3:.3f}")
    row("**speed-up, frame 1**", lambda r: f"**{ratio(r, 0, 1):.2f}×**")
    row(f"frames 2–{n}: interp s / base s (mean)", lambda r: f"{sum(f['wall_ms'] for f in frames(r, 1, n)) / (n - 1) / 1e3:.3f} / "
        f"{sum(f['verify']['base_wall_ms'] for f in frames(r, 1, n)) / (n - 1) / 1e3:.3f}")
    row(f"**speed-up, frames 2–{n}**", lambda r: f"**{ratio(r, 1, n):.2f}×**")
    tail = max(1, n - 10)
    row(f"speed-up, frames {tail + 1}–{n}", lambda r: f"{ratio(r, tail, n):.2f}×")
    total = first["frames"][0]["pixels"]["total"]
    for p in ("fast", "interpolate", "slow", "background"):
        row(f"pixels {p}, frames 2–{n}", lambda r, p=p: f"{100 * sum(f['pixels'][p] for f in frames(r, 1, n)) / (total * (n - 1)):.1f}%")
    for key, label in (("reprojected_cells", "cells reprojected per frame"),
                       ("faces", "of last frame's cells, placed to reproject"),
                       ("culled_cells", "culled whole (another object may hide them)"),
                       ("culled_pieces_drawn", "clear pieces of culled faces drawn"),
                       ("shaft_culls", "shaft culls per frame (adaptive)")):
        row(label, lambda r, key=key: f"{sum(f['reprojection'][key] for f in frames(r, 1, n)) / (n - 1):.0f}")
    print()
    print(f"Time split, frames 2–{n}, ms per frame (reprojection: wall time, before the tiles start; "
          f"the others: thread time summed over the {first['threads']} workers, builds apart):\n")
    keys = ["reprojection", "span_fill", "interpolation", "slow_path", "build", "background"]
    print("| ε | " + " | ".join(keys) + " |")
    print("| --- |" + " --- |" * len(keys))
    for e in args.epsilon:
        fr = frames(runs[e], 1, n)
        print(f"| {e} | " + " | ".join(f"{sum(f['time_split_ms'][k] for f in fr) / len(fr):.1f}" for k in keys) + " |")
    print()
    threads = first["threads"]
    print(f"Table I with the fast path: thread time per pixel by path, frames 2–{n}, builds "
          f"included; base: its wall time × {threads} threads per pixel (same frames).\n")
    print("| ε | path | µs per pixel | base / path |")
    print("| --- | --- | --- | --- |")
    for e in args.epsilon:
        fr = frames(runs[e], 1, n)
        base_us = sum(f["verify"]["base_wall_ms"] for f in fr) * 1e3 * threads / (total * len(fr))
        print(f"| {e} | base | {base_us:.2f} | 1.00× |")
        for p in ("fast", "interpolate", "slow"):
            px = sum(f["pixels"][p] for f in fr)
            us = sum(f["path_cost_us_per_pixel"][p] * f["pixels"][p] for f in fr) / px if px else 0.0
            print(f"| {e} | {p} | {us:.2f} | {base_us / us if us else 0:.2f}× |")
    series = [("base", "#444444", [f["verify"]["base_wall_ms"] for f in first["frames"]])]
    colours = ["#7b2cbf", "#2a9d8f", "#e76f51"]
    for k, e in enumerate(args.epsilon):
        series.append((f"interp ε = {e}", colours[k % 3], [f["wall_ms"] for f in runs[e]["frames"]]))
    title = f"{os.path.basename(args.scene)} walk, {args.size}: ms per frame"
    svg = os.path.join(args.plot_dir, "walk_timing.svg")
    svg_plot(series, svg, title)
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        plt.figure(figsize=(8, 4))
        for label, colour, ys in series:
            plt.plot(range(1, len(ys) + 1), ys, label=label, color=colour)
        plt.xlabel("frame")
        plt.ylabel("ms per frame")
        plt.title(title)
        plt.legend()
        plt.savefig(os.path.join(args.plot_dir, "walk_timing.png"), dpi=100)
    except ImportError:
        pass
    print(f"\n![per-frame timing]({os.path.relpath(svg, os.path.join(ROOT, 'bench'))})")


if __name__ == "__main__":
    main()
