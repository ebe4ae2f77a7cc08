#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Regenerates the image-regression references: every scene of scenes/ from its camera
# ("default") and from each named view, at 160x120. Run it only when a rendering change
# is intended, look at the new images, and say why in the commit.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
irt=${IRT:-$root/build/release/app/irt}
out=$root/tests/data/reference
rm -f "$out"/*.png
for scene in "$root"/scenes/*.json; do
    stem=$(basename "$scene" .json)
    views=$("$irt" validate "$scene" | sed -n 's/^  views: *[0-9]* (\(.*\))$/\1/p' | tr -d ' ' | tr ',' ' ')
    for view in default $views; do
        flag=()
        [[ $view != default ]] && flag=(--view "$view")
        "$irt" render "$scene" "${flag[@]}" --size 160x120 --out "$out/$stem.$view.png" -q
    done
done
ls "$out"/*.png | wc -l
