#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Screenshots of irt-studio on the museum scene under Xvfb, into docs/images/.
# Usage: tools/studio-screenshots.sh [build-dir]   (default: build/release, the preset's)
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$root/build/release}"
studio="$build/app/irt-studio"
[ -x "$studio" ] || { echo "no $studio; build the irt-studio target first" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "xvfb-run missing (tools/install-deps.sh installs it)" >&2; exit 1; }
mkdir -p "$root/docs/images"
# A private settings folder, so the grab shows the default layout and no recovery prompt.
export XDG_CONFIG_HOME="$(mktemp -d)" XDG_DATA_HOME="$(mktemp -d)"
trap 'rm -rf "$XDG_CONFIG_HOME" "$XDG_DATA_HOME"' EXIT
cd "$root"
shoot() {
    local name=$1
    shift
    rm -rf "$XDG_CONFIG_HOME"/* "$XDG_DATA_HOME"/*
    xvfb-run -a -s "-screen 0 1600x1000x24" \
        "$studio" scenes/museum.json --screenshot "$root/docs/images/$name.png" "$@"
    echo "wrote docs/images/$name.png"
}
shoot studio-main
shoot studio-paths --debug-view paths --side-by-side
shoot studio-linetree --debug-view linetree --side-by-side --select painting_still_life
