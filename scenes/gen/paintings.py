# SPDX-License-Identifier: MIT
"""The bundled image textures: eight small procedural "paintings" for the museum, a UV test
grid and a wood grain, written as PNGs with scenelib.write_png.

Each image is a function of (x, y) in [0, 1]^2 with y = 0 at the image's BOTTOM row, the
way the scene format's (u, v) reads it; every one is left/right and up/down asymmetric so a
mirrored or flipped mapping shows. Pixels are 3x3 supersampled, so edges are smooth.
Run through make_museum.py, which writes them into scenes/textures/.
"""

import math
import os

from scenelib import write_png


def _mix(a, b, t):
    t = max(0.0, min(1.0, t))
    return (a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t)


def _smooth(e0, e1, x):
    t = max(0.0, min(1.0, (x - e0) / (e1 - e0)))
    return t * t * (3 - 2 * t)


def landscape(x, y):
    """Green hills under a blue sky, sun at the upper left, a lake at the lower right."""
    c = _mix((0.95, 0.9, 0.75), (0.25, 0.45, 0.85), (y - 0.45) / 0.55)
    if (x - 0.22) ** 2 + ((y - 0.8) * 0.75) ** 2 < 0.09 ** 2:
        c = (1.0, 0.9, 0.35)
    hill1 = 0.42 + 0.07 * math.sin(7.0 * x + 0.5) + 0.04 * math.sin(17.0 * x)
    hill2 = 0.3 + 0.05 * math.sin(5.0 * x + 2.0)
    if y < hill1:
        c = _mix((0.2, 0.45, 0.2), (0.35, 0.6, 0.3), (y - 0.2) / 0.3)
    if y < hill2:
        c = (0.15, 0.35, 0.12)
    if (x - 0.78) ** 2 / 0.04 + (y - 0.12) ** 2 / 0.006 < 1.0:
        c = _mix((0.15, 0.3, 0.6), (0.4, 0.6, 0.85), (y - 0.05) / 0.12)
    return c


def mondrian(x, y):
    """Black grid lines with red, blue and yellow fields, red block at the upper left."""
    line = 0.022
    for gx in (0.3, 0.78):
        if abs(x - gx) < line:
            return (0.05, 0.05, 0.05)
    for gy in (0.62, 0.22):
        if abs(y - gy) < line * 1.33:
            return (0.05, 0.05, 0.05)
    if x < 0.3 and y > 0.62:
        return (0.85, 0.1, 0.1)
    if x > 0.78 and y < 0.22:
        return (0.1, 0.2, 0.7)
    if x > 0.78 and y > 0.62 and abs(x - 0.9) > line:
        return (0.95, 0.85, 0.15)
    return (0.93, 0.92, 0.88)


def sunset(x, y):
    """Orange sky over a purple sea, the sun half-set right of centre, with its reflection."""
    if y > 0.4:
        c = _mix((1.0, 0.55, 0.2), (0.35, 0.15, 0.45), (y - 0.4) / 0.6)
        if (x - 0.62) ** 2 + ((y - 0.4) * 0.75) ** 2 < 0.13 ** 2:
            c = (1.0, 0.85, 0.4)
    else:
        c = _mix((0.1, 0.05, 0.25), (0.45, 0.2, 0.35), y / 0.4)
        band = math.sin(y * 90.0) > 0.3
        if band and abs(x - 0.62) < 0.13 * (0.4 + y * 1.5):
            c = (0.95, 0.6, 0.3)
    return c


def circles(x, y):
    """Concentric rings on a dark ground, biggest at the lower left."""
    c = (0.12, 0.1, 0.14)
    for cx, cy, rad, cols in (
        (0.3, 0.38, 0.3, [(0.9, 0.2, 0.2), (0.95, 0.8, 0.2), (0.2, 0.3, 0.8), (0.1, 0.1, 0.1)]),
        (0.75, 0.72, 0.18, [(0.2, 0.7, 0.4), (0.9, 0.9, 0.85), (0.7, 0.2, 0.6)]),
        (0.8, 0.22, 0.1, [(0.95, 0.5, 0.1), (0.2, 0.2, 0.6)]),
    ):
        d = math.hypot(x - cx, (y - cy) * 0.75)
        if d < rad:
            c = cols[min(len(cols) - 1, int(d / rad * len(cols)))]
    return c


def mountains(x, y):
    """Snow-capped peaks, the tallest left of centre, green meadow in front."""
    c = _mix((0.85, 0.9, 0.95), (0.35, 0.55, 0.85), y)
    for px, ph, w in ((0.35, 0.85, 0.3), (0.7, 0.65, 0.25), (0.95, 0.55, 0.2)):
        top = ph - abs(x - px) / w * (ph - 0.25)
        if y < top:
            c = (0.45, 0.4, 0.42) if x < px else (0.35, 0.32, 0.36)
            if y > top - 0.08 - 0.3 * (ph - 0.55) and y > 0.6:
                c = (0.97, 0.97, 1.0)
    if y < 0.22 + 0.03 * math.sin(9 * x):
        c = _mix((0.2, 0.5, 0.15), (0.4, 0.65, 0.25), y / 0.25)
    return c


_STARS = [(0.08, 0.85), (0.2, 0.62), (0.33, 0.9), (0.45, 0.7), (0.58, 0.88), (0.12, 0.45),
          (0.5, 0.52), (0.66, 0.6), (0.9, 0.45), (0.28, 0.35)]


def night(x, y):
    """A swirling night sky with stars and a crescent moon at the upper right, dark hills."""
    s = math.sin(12 * x + 4 * math.sin(6 * y)) * math.cos(9 * y - 3 * x)
    c = _mix((0.05, 0.08, 0.3), (0.25, 0.35, 0.7), 0.5 + 0.5 * s)
    for sx, sy in _STARS:
        d = math.hypot(x - sx, (y - sy) * 0.75)
        if d < 0.025:
            c = (1.0, 0.95, 0.5)
        elif d < 0.045:
            c = _mix(c, (0.9, 0.85, 0.4), 0.5)
    if math.hypot(x - 0.84, (y - 0.82) * 0.75) < 0.09 and math.hypot(x - 0.8, (y - 0.85) * 0.75) > 0.08:
        c = (1.0, 0.95, 0.7)
    if y < 0.18 + 0.1 * math.sin(3 * x + 1.0) * (1 - x):
        c = (0.03, 0.05, 0.04)
    return c


def waves(x, y):
    """Op-art black and white waves whose period shrinks towards the right and the top."""
    phase = (y * (8 + 6 * x) + 0.08 * math.sin(14 * x + 6 * y)) * 2 * math.pi
    return (0.95, 0.95, 0.92) if math.sin(phase) > 0 else (0.06, 0.06, 0.08)


def still_life(x, y):
    """A blue vase left of centre and two red apples on a brown table, dark background."""
    c = _mix((0.08, 0.06, 0.05), (0.22, 0.18, 0.14), y)
    if y < 0.3:
        c = _mix((0.35, 0.2, 0.1), (0.5, 0.3, 0.15), y / 0.3)
    if ((x - 0.35) / 0.14) ** 2 + ((y - 0.45) / 0.22) ** 2 < 1.0 or (abs(x - 0.35) < 0.05 and 0.55 < y < 0.78):
        c = _mix((0.1, 0.2, 0.55), (0.35, 0.5, 0.85), 1 - abs(x - 0.3) / 0.15)
    for ax, ay, ar in ((0.65, 0.28, 0.08), (0.8, 0.25, 0.065)):
        d = math.hypot(x - ax, (y - ay) * 0.75)
        if d < ar:
            c = _mix((0.85, 0.15, 0.1), (0.5, 0.05, 0.05), d / ar)
    return c


def uvgrid(x, y):
    """u in red, v in green, a grid every 1/8, and an "F" in the lower-left cell."""
    c = (0.15 + 0.8 * x, 0.15 + 0.8 * y, 0.35)
    gx, gy = (x * 8) % 1.0, (y * 8) % 1.0
    if gx < 0.06 or gy < 0.06:
        c = (0.05, 0.05, 0.05)
    # an "F" (stem and two bars, opening to the right, top bar the longer) in cell (0, 0)
    if x < 0.125 and y < 0.125:
        u, v = x * 8, y * 8
        if (0.25 < u < 0.4 and 0.15 < v < 0.85) or (0.25 < u < 0.8 and 0.7 < v < 0.85) or \
           (0.25 < u < 0.65 and 0.45 < v < 0.58):
            c = (1.0, 1.0, 1.0)
    return c


def wood(x, y):
    """Wood grain running along u."""
    ring = math.sin((y * 22 + 1.5 * math.sin(x * 5 + y * 3) + 0.4 * math.sin(x * 23)) * math.pi)
    return _mix((0.42, 0.25, 0.12), (0.62, 0.42, 0.24), 0.5 + 0.5 * ring)


# name -> (function, width, height); names are also the file stems.
IMAGES = {
    "landscape": (landscape, 128, 96),
    "mondrian": (mondrian, 128, 96),
    "sunset": (sunset, 128, 96),
    "circles": (circles, 128, 96),
    "mountains": (mountains, 128, 96),
    "night": (night, 128, 96),
    "waves": (waves, 128, 96),
    "still_life": (still_life, 128, 96),
    "uvgrid": (uvgrid, 128, 128),
    "wood": (wood, 128, 64),
}
PAINTINGS = ["landscape", "mondrian", "sunset", "circles", "mountains", "night", "waves", "still_life"]


def render(fn, w, h, ss=3):
    rows = []
    for j in range(h):
        row = []
        for i in range(w):
            acc = [0.0, 0.0, 0.0]
            for a in range(ss):
                for b in range(ss):
                    x = (i + (a + 0.5) / ss) / w
                    y = 1.0 - (j + (b + 0.5) / ss) / h  # row 0 is the top of the image
                    c = fn(x, y)
                    acc[0] += c[0]
                    acc[1] += c[1]
                    acc[2] += c[2]
            n = ss * ss
            row.append((acc[0] / n, acc[1] / n, acc[2] / n))
        rows.append(row)
    return rows


def write_all(folder):
    os.makedirs(folder, exist_ok=True)
    for name, (fn, w, h) in IMAGES.items():
        write_png(os.path.join(folder, name + ".png"), w, h, render(fn, w, h))
