#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""The paper's Fig. 25 for the museum (SPEC 7): average time per frame under a memory cap,
normalised to no cap, for caps from the first frame's memory to no cap; and a long looped
run that must stay flat in memory under the cap. Runs build/release/bench/irt_bench_memory, writes
bench/memory/fig25.json, fig25.svg and long_run.json, and prints a Markdown summary.

    python3 bench/memory_bench.py [--frames 60] [--size 400x300] [--long 600] [--threads 0]
"""
import argparse
import json
import math
import os
import subprocess
import statistics

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(args, limit_mb, frames, size):
    cmd = [args.exe, os.path.join(ROOT, "scenes/museum.json"), "--frames", str(frames),
           "--size", size, "--evict-age", str(args.evict_age), "--threads", str(args.threads)]
    if limit_mb:
        cmd += ["--limit-mb", "%.6f" % (math.ceil(limit_mb * 1e6) / 1e6)]  # not under it
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return [json.loads(line) for line in out.splitlines() if line.strip()]


def fastest_frames_ms(runs):
    """Mean over frames 2.. (frame 1 is the same for every cap) of each frame's fastest run."""
    return statistics.mean(min(r[i]["wall_ms"] for r in runs) for i in range(1, len(runs[0])))


def svg(points, path):
    w, h, m = 480, 320, 50
    xs = [p[0] for p in points]
    ys = [p[1] for p in points]
    x0, x1 = min(xs), max(xs)
    y0, y1 = min(1.0, min(ys)) - 0.01, max(ys) + 0.01
    sx = lambda x: m + (w - 2 * m) * (x - x0) / max(x1 - x0, 1e-9)
    sy = lambda y: h - m - (h - 2 * m) * (y - y0) / max(y1 - y0, 1e-9)
    line = " ".join("%.1f,%.1f" % (sx(x), sy(y)) for x, y in points)
    dots = "".join('<circle cx="%.1f" cy="%.1f" r="3"/>' % (sx(x), sy(y)) for x, y in points)
    with open(path, "w") as f:
        f.write('<svg xmlns="http://www.w3.org/2000/svg" width="%d" height="%d">' % (w, h))
        f.write('<rect width="100%" height="100%" fill="white"/>')
        f.write('<polyline fill="none" stroke="black" points="%s"/>%s' % (line, dots))
        f.write('<text x="%d" y="%d" font-size="12">cache cap (MB; rightmost = no cap)</text>'
                % (m, h - 10))
        f.write('<text x="5" y="20" font-size="12">time per frame / no cap '
                '(%.3f to %.3f)</text></svg>\n' % (y0, y1))


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--frames", type=int, default=60)
    p.add_argument("--size", default="400x300")
    p.add_argument("--long", type=int, default=600)
    p.add_argument("--long-size", default="160x120")
    p.add_argument("--threads", type=int, default=0)
    p.add_argument("--evict-age", type=int, default=2)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--exe", default=os.path.join(ROOT, "build/release/bench/irt_bench_memory"))
    args = p.parse_args()
    outdir = os.path.join(ROOT, "bench/memory")
    os.makedirs(outdir, exist_ok=True)

    # One uncapped run sets the caps; then the repeats go round all configurations in turn,
    # so that the machine's drift falls on all of them alike. A configuration's time is the
    # mean over frames 2.. of each frame's fastest run: robust to a spike in any one run.
    first_run = run(args, 0, args.frames, args.size)
    first = first_run[0]["memory_bytes"]["total"] / 2**20
    last = first_run[-1]["memory_bytes"]["total"] / 2**20
    caps = [first + (last - first) * k for k in (0.0, 0.25, 0.5, 0.75)]
    runs = {cap: [] for cap in caps}
    free = [first_run]
    for rep in range(args.repeat):
        if rep > 0:
            free.append(run(args, 0, args.frames, args.size))
        for cap in caps:
            runs[cap].append(run(args, cap, args.frames, args.size))
    base = fastest_frames_ms(free)
    rows = []
    for cap in caps:
        best = runs[cap][0]  # the sweep is deterministic: memory figures agree across runs
        rows.append({"cap_mb": cap, "ratio": fastest_frames_ms(runs[cap]) / base,
                     "max_live_mb": max(f["memory_bytes"]["total"] for f in best) / 2**20,
                     "evicted_cells": sum(f["evicted_cells"] for f in best),
                     "frames_over_cap": sum(f["memory_bytes"]["total"] > f["memory_limit_bytes"]
                                            for f in best),
                     "frames_to_age_1": sum(f.get("sweep_age") == 1 for f in best),
                     "sweep_ms_mean": statistics.mean(f["sweep_ms"] for f in best),
                     "max_high_water_mb": max(f["memory_peak_bytes"] for f in best) / 2**20,
                     "max_reserved_mb": max(f["memory_reserved_bytes"]["total"]
                                            for f in best) / 2**20,
                     "peak_rss_mb": max(r[-1]["peak_rss_bytes"] for r in runs[cap]) / 2**20,
                     "rss_growth_mb": max(r[-1]["peak_rss_bytes"] - r[-1]["rss_start_bytes"]
                                          for r in runs[cap]) / 2**20})
    rows.append({"cap_mb": None, "ratio": 1.0, "max_live_mb": last,
                 "max_high_water_mb": last,
                 "max_reserved_mb": max(f["memory_reserved_bytes"]["total"]
                                        for f in free[0]) / 2**20,
                 "peak_rss_mb": max(r[-1]["peak_rss_bytes"] for r in free) / 2**20,
                 "rss_growth_mb": max(r[-1]["peak_rss_bytes"] - r[-1]["rss_start_bytes"]
                                      for r in free) / 2**20})
    with open(os.path.join(outdir, "fig25.json"), "w") as f:
        json.dump({"first_frame_mb": first, "no_cap_mb": last, "rows": rows}, f, indent=2)
    svg([(r["cap_mb"] if r["cap_mb"] else last * 1.1, r["ratio"]) for r in rows],
        os.path.join(outdir, "fig25.svg"))

    # The long run: the path looped, capped at the first frame's memory.
    lr_free = run(args, 0, 1, args.long_size)
    cap = lr_free[0]["memory_bytes"]["total"] / 2**20
    lr = run(args, cap, args.long, args.long_size)
    with open(os.path.join(outdir, "long_run.json"), "w") as f:
        json.dump([{k: x[k] for k in ("frame", "wall_ms", "memory_bytes", "memory_peak_bytes",
                                       "evicted_cells", "sweep_ms", "rss_bytes")} for x in lr],
                  f)
    tenth = max(1, len(lr) // 10)
    print("## Fig. 25: museum, %d frames at %s, evict age %d" % (args.frames, args.size,
                                                                   args.evict_age))
    print("first frame %.2f MB, no cap %.2f MB (cache live bytes); no-cap mean %.1f ms/frame; "
          "fast path: %s\n" % (first, last, base, free[0][0].get("fast_path", "off")))
    print("| cap (MB) | time / no cap | max live after a frame (MB) | frames over cap "
          "| frames swept to age 1 | evicted cells | mean sweep (ms) | max in-frame high-water (MB) "
          "| max reserved (MB) | peak RSS (MB) | peak RSS − RSS before frame 1 (MB) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print("| %s | %.3f | %.2f | %s | %s | %s | %s | %.2f | %.2f | %.0f | %.1f |" % (
            "none" if r["cap_mb"] is None else "%.2f" % r["cap_mb"], r["ratio"], r["max_live_mb"],
            r.get("frames_over_cap", "-"), r.get("frames_to_age_1", "-"),
            r.get("evicted_cells", "-"),
            "%.2f" % r["sweep_ms_mean"] if "sweep_ms_mean" in r else "-",
            r["max_high_water_mb"], r["max_reserved_mb"], r["peak_rss_mb"], r["rss_growth_mb"]))
    live = [x["memory_bytes"]["total"] / 2**20 for x in lr]
    print("\n## Long run: %d frames at %s, cap %.2f MB" % (args.long, args.long_size, cap))
    print("max live after any frame %.2f MB (frames over the cap: %d); mean ms/frame first tenth "
          "%.1f, last tenth %.1f; RSS first tenth end %.0f MB, end %.0f MB" % (
              max(live), sum(x["memory_bytes"]["total"] > x["memory_limit_bytes"] for x in lr), statistics.mean(x["wall_ms"] for x in lr[1:tenth]),
              statistics.mean(x["wall_ms"] for x in lr[-tenth:]),
              lr[tenth]["rss_bytes"] / 2**20, lr[-1]["rss_bytes"] / 2**20))


if __name__ == "__main__":
    main()
