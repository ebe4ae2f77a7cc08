#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# Time POV-Ray 3.7 on an irt scene (default: scenes/museum.json at 1200x900), for comparison
# with irt's base ray tracer on the same scene, size and thread count.
#
# Converts the scene with json2pov.py, renders with no anti-aliasing, THREADS threads (2) and
# no display into a temporary folder, and prints POV-Ray's own trace time plus the wall time
# of the whole povray run (parse + bounding + trace + write). The last line is
# machine-readable:
#   povray_trace_seconds=0.61 povray_wall_seconds=0.9
#
# Usage: bench/povray/run.sh [SCENE.json] [WIDTH HEIGHT]
# Environment: THREADS (default 2), VIEW (a named view instead of the default camera),
#              KEEP=1 (keep the temporary folder with the .pov, image and log).
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
scene="${1:-$root/scenes/museum.json}"
width="${2:-1200}"
height="${3:-900}"
threads="${THREADS:-2}"

command -v povray >/dev/null || { echo "povray not found" >&2; exit 1; }
tmp="$(mktemp -d)"
if [[ "${KEEP:-0}" != 1 ]]; then trap 'rm -rf "$tmp"' EXIT; else echo "keeping $tmp" >&2; fi

view_args=()
[[ -n "${VIEW:-}" ]] && view_args=(--view "$VIEW")
python3 "$here/json2pov.py" "$scene" -o "$tmp/scene.pov" "${view_args[@]}"

start=$(date +%s.%N)
# +FN: PNG output; -A: no anti-aliasing; -D: no display; -V: quiet; stats go to stderr.
if ! povray +I"$tmp/scene.pov" +O"$tmp/scene.png" +FN +W"$width" +H"$height" -A +WT"$threads" -D -V \
        +L"$(dirname "$scene")" >"$tmp/povray.log" 2>&1; then
    cat "$tmp/povray.log" >&2
    echo "povray failed" >&2
    exit 1
fi
end=$(date +%s.%N)

# "  Trace Time:       0 hours  0 minutes  1 seconds (1.234 seconds)"
trace=$(sed -n 's/.*Trace Time:.*(\([0-9.]*\) seconds).*/\1/p' "$tmp/povray.log" | tail -n 1)
[[ -n "$trace" ]] || { cat "$tmp/povray.log" >&2; echo "no 'Trace Time' in POV-Ray's output" >&2; exit 1; }
wall=$(python3 -c "print('%.3f' % ($end - $start))")

grep -E "Parse Time|Bounding Time|Trace Time|Rays:|Shadow Ray Tests|Reflected Rays|Refracted Rays" \
    "$tmp/povray.log" >&2 || true
echo "scene=$(basename "$scene") size=${width}x${height} threads=$threads"
echo "povray_trace_seconds=$trace povray_wall_seconds=$wall"
