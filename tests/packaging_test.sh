#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Builds the Debian package from a configured build tree and checks what it installs:
# both programs, the studio's desktop entry and icon, the bundled scenes.
# Usage: tests/packaging_test.sh BUILD_DIR
set -euo pipefail
build=$1
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
(cd "$build" && cpack -G DEB -B "$out" >"$out/cpack.log" 2>&1) || { cat "$out/cpack.log"; exit 1; }
deb=$(ls "$out"/*.deb)
listing=$(dpkg-deb -c "$deb")
for f in ./usr/bin/irt ./usr/bin/irt-studio ./usr/share/applications/irt-studio.desktop \
    ./usr/share/icons/hicolor/scalable/apps/irt-studio.svg ./usr/share/irt/scenes/museum.json; do
    grep -q " $f\$" <<<"$listing" || { echo "missing from $deb: $f"; exit 1; }
done
dpkg-deb -f "$deb" Depends | grep -q libqt6 || { echo "no Qt dependency recorded"; exit 1; }
echo "ok: $(basename "$deb")"
