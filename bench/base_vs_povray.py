#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Base ray tracer against POV-Ray 3.7 on the museum, side by side in one run.

Alternates irt's ray benchmark (build/release/bench/irt_bench_rays) and POV-Ray
(bench/povray/run.sh) ROUNDS times on the same scene, size and thread count, and reports
the best time of each, so both see the same machine load. Prints a Markdown table for
bench/RESULTS.md.

Usage: bench/base_vs_povray.py [--scene scenes/museum.json] [--size 1200x900] [--rounds 3]
"""
import argparse
import os
import re
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def run(cmd):
    return subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=ROOT)


def fields(text):
    return {k: v for k, v in re.findall(r"(\w+)=([^\s]+)", text)}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scene", default="scenes/museum.json")
    ap.add_argument("--size", default="1200x900")
    ap.add_argument("--rounds", type=int, default=3)
    args = ap.parse_args()
    w, h = args.size.split("x")
    bench = os.path.join(ROOT, "build/release/bench/irt_bench_rays")
    if not os.path.exists(bench):
        sys.exit("build first: cmake --preset release && cmake --build --preset release")

    irt_runs, pov_runs = [], []
    for r in range(args.rounds):
        out = run([bench, args.scene, args.size, "1"]).stdout
        irt_runs.append(out)
        pov = run(["bash", "bench/povray/run.sh", args.scene, w, h])
        pov_runs.append(fields(pov.stdout.splitlines()[-1]))
        print(f"round {r + 1}: irt done, povray trace {pov_runs[-1]['povray_trace_seconds']} s",
              file=sys.stderr)

    def best_frame(threads):
        times = []
        for out in irt_runs:
            for line in out.splitlines():
                f = fields(line)
                if f.get("threads") == str(threads):
                    times.append(float(f["frame_s"]))
        return min(times)

    def best(key):
        return max(float(fields(line)[key]) for out in irt_runs for line in out.splitlines()
                   if key in fields(line))

    head = fields(irt_runs[0].splitlines()[0])
    cores = int(head["cores"])
    irt1, irt2 = best_frame(1), best_frame(cores)
    pov_trace = min(float(p["povray_trace_seconds"]) for p in pov_runs)
    pov_wall = min(float(p["povray_wall_seconds"]) for p in pov_runs)
    print(f"Scene `{args.scene}` at {args.size}, {head['primitives']} primitives, "
          f"{head['lights']} lights, best of {args.rounds} alternating rounds, {cores} cores.\n")
    print("| measure | value |")
    print("| --- | --- |")
    print(f"| irt base, 1 thread, s/frame | {irt1:.3f} |")
    print(f"| irt base, {cores} threads, s/frame | {irt2:.3f} |")
    print(f"| irt scaling 1 → {cores} threads | {irt1 / irt2:.2f}× |")
    print(f"| eye rays (nearest hit), Mrays/s, {cores} threads | {best('eye_mrays_per_s'):.2f} |")
    print(f"| shadow rays (any hit), Mrays/s, {cores} threads | {best('shadow_mrays_per_s'):.2f} |")
    print(f"| all rays of a frame, Mrays/s, {cores} threads | {best('all_mrays_per_s'):.2f} |")
    print(f"| POV-Ray 3.7 trace time, {cores} threads, s | {pov_trace:.3f} |")
    print(f"| POV-Ray 3.7 whole run (parse, bound, trace, write), s | {pov_wall:.3f} |")
    print(f"| **POV-Ray trace time / irt frame time** | **{pov_trace / irt2:.2f}×** |")


if __name__ == "__main__":
    main()
