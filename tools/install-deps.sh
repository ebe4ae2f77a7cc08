#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
#
# Installs every Debian 12 package that building and testing irt needs, and only what is
# missing (so a machine that has them all is not touched and needs no network).
set -euo pipefail

packages=(
    build-essential cmake ninja-build pkg-config git python3
    libembree-dev libtbb-dev libglm-dev libopenimageio-dev openimageio-tools
    nlohmann-json3-dev libgtest-dev libcli11-dev
    clang-14 libclang-rt-14-dev
    qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev
    libgl-dev libegl-dev libgles-dev libosmesa6-dev libegl-mesa0 libgl1-mesa-dri
    xvfb xauth
)

missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
    echo "irt: installing ${missing[*]}"
    sudo=""
    [[ $(id -u) -ne 0 ]] && sudo=sudo
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
