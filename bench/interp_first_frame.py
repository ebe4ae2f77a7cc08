#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Interpolant renderer against the base tracer on a first frame (no reprojection).

Runs `irt render --mode interp --verify` (which renders base in the same process right
after, so both see the same machine) on the museum at 1200x900, ε = 0.1, once with every
core and once with 1 thread for the per-path costs of the paper's Table I. Prints Markdown
for bench/RESULTS.md.

Usage: bench/interp_first_frame.py [--scene scenes/museum.json] [--size 1200x900] [--epsilon 0.1]
"""
import argparse
import json
import os
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
IRT = os.path.join(ROOT, "build/release/app/irt")


def render(scene, size, eps, threads, tmp):
    stats = os.path.join(tmp, f"stats-{threads}.json")
    cmd = [IRT, "render", scene, "--mode", "interp", "--epsilon", str(eps), "--verify",
           "--size", size, "--threads", str(threads), "--out", os.path.join(tmp, "x.exr"),
           "--stats", stats, "-q"]
    r = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        sys.exit(r.stderr)
    with open(stats) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/museum.json")
    ap.add_argument("--size", default="1200x900")
    ap.add_argument("--epsilon", type=float, default=0.1)
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        full = render(args.scene, args.size, args.epsilon, os.cpu_count(), tmp)
        single = render(args.scene, args.size, args.epsilon, 1, tmp)
    f, s = full["frames"][0], single["frames"][0]
    px = f["pixels"]
    total = px["total"]
    v = f["verify"]
    print(f"Scene `{args.scene}` at {args.size}, ε = {args.epsilon}, first frame, "
          f"{full['threads']} threads.\n")
    print("| measure | value |")
    print("| --- | --- |")
    print(f"| interp frame, s | {f['wall_ms'] / 1e3:.3f} |")
    print(f"| base frame (same run), s | {v['base_wall_ms'] / 1e3:.3f} |")
    print(f"| **base time / interp time** | **{v['base_wall_ms'] / f['wall_ms']:.2f}×** |")
    print(f"| verify: violations, max ratio, PSNR | {v['violations']}, {float(v['max_ratio']):.4f}, "
          f"{float(v['psnr']):.1f} dB |")
    i = f["interpolants"]
    print(f"| interpolants built / valid | {i['built']} / {i['valid']} |")
    u = f["unique_rays"]
    print(f"| sample rays traced / looked up (unique-ray savings) | {u['traced']} / {u['lookups']} "
          f"({100 * u['savings']:.0f}%) |")
    print(f"| linetree + sample + ray-tree memory, MB | {f['memory']['total_bytes'] / 2**20:.1f} |")
    print("\nPixels per path and slow-path reason:\n")
    print("| path | pixels | share |")
    print("| --- | --- | --- |")
    for name in ("interpolate", "slow", "background"):
        print(f"| {name} | {px[name]} | {100 * px[name] / total:.1f}% |")
    for name, n in sorted(f["slow_reasons"].items(), key=lambda kv: -kv[1]):
        if n:
            print(f"| slow: {name} | {n} | {100 * n / total:.1f}% |")
    base_us = 1e3 * s["verify"]["base_wall_ms"] / total
    print(f"\nAverage cost per pixel, 1 thread (Table I); base: {base_us:.2f} µs/pixel.\n")
    print("| path | µs per pixel | relative to base |")
    print("| --- | --- | --- |")
    for name, us in s["path_cost_us_per_pixel"].items():
        if s["pixels"][name]:
            print(f"| {name} | {us:.2f} | {us / base_us:.2f}× |")


if __name__ == "__main__":
    main()
