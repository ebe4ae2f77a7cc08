#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Generate scenes/museum.json (and the PNG textures in scenes/textures/).

The museum room of Bala, Dorsey & Teller 1999, rebuilt: a 24 m x 16 m x 6 m hall with a
coffered ceiling and three skylights, two rows of reeded columns, eight framed paintings,
a wall mirror, railings, benches, six pedestals with glass, chrome, porcelain and gilt
objects, and a nested-CSG bronze sculpture on a plinth. A directional sun comes in through
the skylights; two point lamps hang under the ceiling.

Deterministic: every number is rounded to 4 decimals when written (scenelib.dumps), so
re-running this script reproduces museum.json byte for byte. It prints the primitive count
(every leaf, CSG leaves included) and checks the `walk` path: the eye stays inside the
room, clear of every object, and no faster than walking speed (room length / 300 per frame,
360 degrees / 150 per frame).

Usage: python3 scenes/gen/make_museum.py [--check]   (--check: compare, don't write)
"""

import math
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)

import paintings  # noqa: E402
from scenelib import Box3, dumps, leaf_world_bounds, leaves, r4, v4  # noqa: E402

SCENES = os.path.dirname(HERE)

# Room: x in [-X, X] (length 24), z in [-Z, Z] (width 16), floor y = 0, ceiling y = H.
X, Z, H = 12.0, 8.0, 6.0
CELL = 2.0  # ceiling coffer grid
SLAB = 0.3  # ceiling thickness
BEAM_W, BEAM_D = 0.2, 0.3  # coffer beam width and depth below the ceiling
SKYLIGHT_CELLS = [(-8.0, -2.0), (-2.0, -2.0), (4.0, -2.0)]  # (x0, z0) of 2 m x 2 m openings
WELL_H = 0.6  # skylight well height above the slab
COLUMN_X = [-8.0, -4.0, 4.0, 8.0]
COLUMN_Z = [-4.0, 4.0]
SUN_DIR = (0.35, -1.0, 0.25)  # the way sunlight travels

EYE_HEIGHT = 1.65
FRAMES = 60
MAX_STEP = 2 * X / 300.0  # metres per frame
MAX_TURN = 360.0 / 150.0  # degrees per frame


def box(lo, hi, **kw):
    o = {}
    o.update(kw)
    o.update({"type": "box", "min": v4(lo), "max": v4(hi)})
    return o


def cyl(base, top, radius, **kw):
    o = dict(kw)
    o.update({"type": "cylinder", "base": v4(base), "top": v4(top), "radius": r4(radius)})
    return o


def cone(base, top, radius, top_radius=0.0, **kw):
    o = dict(kw)
    o.update({"type": "cone", "base": v4(base), "top": v4(top), "radius": r4(radius)})
    if top_radius:
        o["top_radius"] = r4(top_radius)
    return o


def sphere(center, radius, **kw):
    o = dict(kw)
    o.update({"type": "sphere", "center": v4(center), "radius": r4(radius)})
    return o


def disk(center, normal, radius, **kw):
    o = dict(kw)
    o.update({"type": "disk", "center": v4(center), "normal": v4(normal), "radius": r4(radius)})
    return o


def polygon(vertices, **kw):
    o = dict(kw)
    o.update({"type": "polygon", "vertices": [v4(p) for p in vertices]})
    return o


def group(name, children, material=None, transform=None, kind="group"):
    o = {"name": name}
    if material:
        o["material"] = material
    if transform:
        o["transform"] = transform
    o["type"] = kind
    o["children"] = children
    return o


def add(a, b, s=1.0):
    return [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]


def box_of(points, **kw):
    b = Box3.of_points(points)
    return box(b.lo, b.hi, **kw)


# Walls: (name, inward normal, right vector for a viewer facing the wall, plane point,
# half length along the wall).
WALLS = [
    ("north", (0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 0.0, -Z), X),
    ("south", (0.0, 0.0, -1.0), (-1.0, 0.0, 0.0), (0.0, 0.0, Z), X),
    ("west", (1.0, 0.0, 0.0), (0.0, 0.0, -1.0), (-X, 0.0, 0.0), Z),
    ("east", (-1.0, 0.0, 0.0), (0.0, 0.0, 1.0), (X, 0.0, 0.0), Z),
]


def on_wall(wall, s, y, d):
    """World point at distance s along the wall (viewer's right), height y, d off the wall."""
    _, n, r, p, _ = wall
    return [p[0] + r[0] * s + n[0] * d, y, p[2] + r[2] * s + n[2] * d]


def wall_box(wall, s0, s1, y0, y1, d0, d1, **kw):
    pts = [on_wall(wall, s, y, d) for s in (s0, s1) for y in (y0, y1) for d in (d0, d1)]
    return box_of(pts, **kw)


def wall_cyl(wall, s0, s1, y, d, radius, **kw):
    return cyl(on_wall(wall, s0, y, d), on_wall(wall, s1, y, d), radius, **kw)


# ---------------------------------------------------------------------------------------


def materials():
    m = {}

    def mat(name, diffuse, specular=None, roughness=None, reflect=None, transmit=None, ior=None,
            texture=None):
        d = {"diffuse": v4(diffuse)}
        if specular is not None:
            d["specular"] = v4(specular)
            d["roughness"] = r4(roughness)
        if reflect is not None:
            d["reflect"] = v4(reflect)
        if transmit is not None:
            d["transmit"] = v4(transmit)
            d["ior"] = r4(ior)
        if texture:
            d["texture"] = texture
        m[name] = d

    mat("plaster", [0.78, 0.75, 0.7])
    mat("moulding", [0.9, 0.88, 0.82], [0.05] * 3, 0.3)
    mat("wainscot", [0.9, 0.9, 0.9], [0.08] * 3, 0.25, texture="wood")
    mat("floor", [1.0, 1.0, 1.0], [0.12] * 3, 0.15, texture="floor_tiles")
    mat("ceiling", [0.85, 0.85, 0.82])
    mat("beam", [0.7, 0.67, 0.6])
    mat("well", [0.92, 0.92, 0.9])
    mat("gilt", [0.6, 0.45, 0.15], [0.5, 0.4, 0.2], 0.15)
    mat("column", [0.85, 0.83, 0.78], [0.15] * 3, 0.2)
    mat("frame", [0.55, 0.4, 0.12], [0.6, 0.5, 0.25], 0.1, reflect=[0.1, 0.08, 0.04])
    mat("brass", [0.5, 0.38, 0.15], [0.5, 0.45, 0.3], 0.12)
    mat("bench_wood", [1.0, 1.0, 1.0], [0.1] * 3, 0.2, texture="wood")
    mat("iron", [0.08, 0.08, 0.09], [0.2] * 3, 0.2)
    mat("stone", [0.6, 0.6, 0.62], [0.05] * 3, 0.25)
    mat("bronze", [0.45, 0.3, 0.15], [0.6, 0.45, 0.3], 0.12, reflect=[0.2, 0.15, 0.1])
    mat("glass", [0.0, 0.0, 0.0], [0.6] * 3, 0.05, reflect=[0.08] * 3, transmit=[0.9] * 3, ior=1.5)
    mat("mirror", [0.03, 0.03, 0.03], reflect=[0.9] * 3)
    mat("chrome", [0.05, 0.05, 0.05], [0.5] * 3, 0.08, reflect=[0.75] * 3)
    mat("porcelain", [0.9, 0.9, 0.95], [0.4] * 3, 0.1)
    mat("label", [0.9, 0.9, 0.85])
    for name in paintings.PAINTINGS:
        mat("painting_" + name, [1.0, 1.0, 1.0], texture=name)
    return m


def textures():
    t = {"floor_tiles": {"checker": {"colors": [[0.8, 0.78, 0.72], [0.42, 0.4, 0.4]], "scale": 8.0}}}
    for name in sorted(paintings.PAINTINGS + ["wood"]):
        t[name] = {"file": "textures/%s.png" % name}
    return t


def floor():
    tiles = []
    size = 4.0
    for ix in range(int(2 * X / size)):
        for iz in range(int(2 * Z / size)):
            x0, z0 = -X + ix * size, -Z + iz * size
            x1, z1 = x0 + size, z0 + size
            # bottom-left, bottom-right, top-right, top-left as seen from above: normal +y
            tiles.append(polygon([[x0, 0, z1], [x1, 0, z1], [x1, 0, z0], [x0, 0, z0]]))
    return group("floor", tiles, "floor")


def walls():
    t = 0.3
    shell = [
        box([-X - t, -0.1, -Z - t], [X + t, H + SLAB, -Z], name="wall_north"),
        box([-X - t, -0.1, Z], [X + t, H + SLAB, Z + t], name="wall_south"),
        box([-X - t, -0.1, -Z], [-X, H + SLAB, Z], name="wall_west"),
        box([X, -0.1, -Z], [X + t, H + SLAB, Z], name="wall_east"),
    ]
    skirting, beads, panels, dado, cornice = [], [], [], [], []
    for wall in WALLS:
        half = wall[4]
        n1 = int(2 * half)  # 1 m skirting boards
        for k in range(n1):
            s0, s1 = -half + k, -half + k + 1
            skirting.append(wall_box(wall, s0, s1, 0.0, 0.18, 0.0, 0.04))
            beads.append(wall_cyl(wall, s0, s1, 0.18, 0.02, 0.025))
            panels.append(wall_box(wall, s0 + 0.12, s1 - 0.12, 0.32, 0.95, 0.0, 0.02))
        for k in range(int(half)):  # 2 m rails and cornice segments
            s0, s1 = -half + 2 * k, -half + 2 * k + 2
            dado.append(wall_cyl(wall, s0, s1, 1.05, 0.02, 0.03))
            cornice.append(wall_box(wall, s0, s1, H - 0.35, H, 0.0, 0.15))
            cornice.append(wall_cyl(wall, s0, s1, H - 0.38, 0.1, 0.04))
    return group("walls", [
        group("wall_shell", shell),
        group("skirting", skirting + beads, "moulding"),
        group("wainscot_panels", panels, "wainscot"),
        group("dado_rail", dado, "moulding"),
        group("cornice", cornice, "moulding"),
    ], "plaster")


def is_skylight(x0, z0):
    return any(abs(x0 - sx) < 1e-9 and abs(z0 - sz) < 1e-9 for sx, sz in SKYLIGHT_CELLS)


def ceiling():
    panels, medallions, wells = [], [], []
    e = 0.02  # panels overlap a little so no sun ray slips through a seam
    for ix in range(int(2 * X / CELL)):
        for iz in range(int(2 * Z / CELL)):
            x0, z0 = -X + ix * CELL, -Z + iz * CELL
            if is_skylight(x0, z0):
                continue
            panels.append(box([x0 - e, H, z0 - e], [x0 + CELL + e, H + SLAB, z0 + CELL + e]))
            medallions.append(disk([x0 + CELL / 2, H - 0.01, z0 + CELL / 2], [0, -1, 0], 0.45))
    for k, (x0, z0) in enumerate(SKYLIGHT_CELLS):
        x1, z1 = x0 + CELL, z0 + CELL
        y0, y1 = H + SLAB - 0.01, H + SLAB + WELL_H
        w = 0.1
        wells += [
            box([x0 - w, y0, z0 - w], [x1 + w, y1, z0]),
            box([x0 - w, y0, z1], [x1 + w, y1, z1 + w]),
            box([x0 - w, y0, z0], [x0, y1, z1]),
            box([x1, y0, z0], [x1 + w, y1, z1]),
        ]
    beams, rosettes = [], []
    zs = [-Z + CELL * k for k in range(1, int(2 * Z / CELL))]
    xs = [-X + CELL * k for k in range(1, int(2 * X / CELL))]
    for z in zs:  # long beams along x
        beams.append(box([-X, H - BEAM_D, z - BEAM_W / 2], [X, H + 0.01, z + BEAM_W / 2]))
    for x in xs:  # cross beams between them
        edges = [-Z] + [z + BEAM_W / 2 for z in zs]
        ends = [z - BEAM_W / 2 for z in zs] + [Z]
        for a, b in zip(edges, ends):
            beams.append(box([x - BEAM_W / 2, H - BEAM_D, a], [x + BEAM_W / 2, H + 0.01, b]))
    for x in xs:
        for z in zs:
            if x in COLUMN_X and z in COLUMN_Z:
                continue  # a column's abacus sits here
            rosettes.append(sphere([x, H - BEAM_D - 0.02, z], 0.1))
    return group("ceiling", [
        group("ceiling_panels", panels),
        group("skylight_wells", wells, "well"),
        group("coffer_beams", beams, "beam"),
        group("rosettes", rosettes, "gilt"),
        group("medallions", medallions, "gilt"),
    ], "ceiling")


def column(name, x, z):
    parts = [
        box([x - 0.4, 0.0, z - 0.4], [x + 0.4, 0.15, z + 0.4]),
        cyl([x, 0.15, z], [x, 0.25, z], 0.36),
        cyl([x, 0.25, z], [x, 0.35, z], 0.31),
        cyl([x, 0.35, z], [x, 5.25, z], 0.26, name=name + "_shaft"),
    ]
    for k in range(12):
        a = math.radians(30.0 * k)
        cx, cz = x + 0.26 * math.cos(a), z + 0.26 * math.sin(a)
        parts.append(cyl([cx, 0.4, cz], [cx, 5.2, cz], 0.035))
    parts.append(cone([x, 5.25, z], [x, 5.5, z], 0.3, 0.42))
    parts.append(box([x - 0.45, 5.5, z - 0.45], [x + 0.45, H - BEAM_D, z + 0.45]))
    return group(name, parts)


def columns():
    cols = []
    for z in COLUMN_Z:
        for x in COLUMN_X:
            cols.append(column("column_%s%d" % ("n" if z < 0 else "s", COLUMN_X.index(x) + 1), x, z))
    return group("columns", cols, "column")


# (painting, wall, position along the wall, width) ; height = 0.75 width (the images are 4:3)
HANGING = [
    ("landscape", "north", -9.0, 2.0), ("mondrian", "north", -3.0, 2.0),
    ("sunset", "north", 3.0, 2.0), ("circles", "north", 9.0, 2.0),
    ("mountains", "south", -6.0, 2.4), ("night", "south", 0.0, 2.4), ("waves", "south", 6.0, 2.4),
    ("still_life", "west", 0.0, 3.2),
]


def framed_painting(name, wall, s, width):
    hw, hh = width / 2, width * 0.375
    yc = 2.5 if width < 3 else 2.9
    n = wall[1]
    corners = [on_wall(wall, s - hw, yc - hh, 0.03), on_wall(wall, s + hw, yc - hh, 0.03),
               on_wall(wall, s + hw, yc + hh, 0.03), on_wall(wall, s - hw, yc + hh, 0.03)]
    f = 0.12
    parts = [
        polygon(corners, name="painting_" + name, material="painting_" + name),
        wall_box(wall, s - hw - f, s + hw + f, yc - hh - f, yc - hh, 0.0, 0.08),
        wall_box(wall, s - hw - f, s + hw + f, yc + hh, yc + hh + f, 0.0, 0.08),
        wall_box(wall, s - hw - f, s - hw, yc - hh, yc + hh, 0.0, 0.08),
        wall_box(wall, s + hw, s + hw + f, yc - hh, yc + hh, 0.0, 0.08),
        wall_box(wall, s - 0.15, s + 0.15, yc - hh - f - 0.25, yc - hh - f - 0.13, 0.0, 0.01,
                 material="label"),
    ]
    ytop = yc + hh + f + 0.12
    arm0 = on_wall(wall, s, ytop, 0.0)
    arm1 = on_wall(wall, s, ytop + 0.05, 0.35)
    parts.append(cyl(arm0, arm1, 0.015, material="iron"))
    parts.append(wall_cyl(wall, s - 0.4 * hw, s + 0.4 * hw, ytop + 0.05, 0.4, 0.05, material="iron"))
    del n
    return group("frame_" + name, parts, "frame")


def paintings_group():
    walls_by_name = {w[0]: w for w in WALLS}
    return group("paintings", [framed_painting(p, walls_by_name[w], s, width) for p, w, s, width in HANGING])


def mirror():
    wall = WALLS[3]
    hw, y0, y1, f = 1.2, 1.3, 4.3, 0.12
    return group("mirror_frame", [
        wall_box(wall, -hw, hw, y0, y1, 0.0, 0.03, name="mirror", material="mirror"),
        wall_box(wall, -hw - f, hw + f, y0 - f, y0, 0.0, 0.08),
        wall_box(wall, -hw - f, hw + f, y1, y1 + f, 0.0, 0.08),
        wall_box(wall, -hw - f, -hw, y0, y1, 0.0, 0.08),
        wall_box(wall, hw, hw + f, y0, y1, 0.0, 0.08),
    ], "frame")


def railing(name, wall, s0, s1, d):
    posts, rails, balls = [], [], []
    n = int(round(s1 - s0)) + 1
    for k in range(n):
        s = s0 + k
        p0, p1 = on_wall(wall, s, 0.0, d), on_wall(wall, s, 0.86, d)
        posts.append(cyl(p0, p1, 0.025))
        balls.append(sphere(on_wall(wall, s, 0.91, d), 0.05))
        if k + 1 < n:
            rails.append(wall_cyl(wall, s, s + 1, 0.82, d, 0.018))
    return group(name, posts + rails + balls)


def railings():
    walls_by_name = {w[0]: w for w in WALLS}
    return group("railings", [
        railing("railing_north", walls_by_name["north"], -11.0, 11.0, 0.7),
        railing("railing_south", walls_by_name["south"], -11.0, 11.0, 0.7),
        railing("railing_west", walls_by_name["west"], -3.0, 3.0, 0.7),
    ], "brass")


def bench(name, x, z):
    L, W, h = 0.9, 0.25, 0.45
    slats = [box([x - L, h, z - W + k * 0.17], [x + L, h + 0.05, z - W + k * 0.17 + 0.15],
                 material="bench_wood") for k in range(3)]
    legs = [box([x + sx * L * 0.85 - 0.04, 0.0, z - W], [x + sx * L * 0.85 + 0.04, h, z + W])
            for sx in (-1, 1)]
    stretcher = cyl([x - L * 0.85, 0.15, z], [x + L * 0.85, 0.15, z], 0.025)
    return group(name, slats + legs + [stretcher], "iron")


def benches():
    return group("benches", [bench("bench_%d" % (k + 1), x, z)
                             for k, (x, z) in enumerate([(-6.0, -5.7), (6.0, -5.7), (-6.0, 5.7), (6.0, 5.7)])])


PEDESTALS = [(-7.0, -2.0), (-7.0, 2.0), (7.0, -2.0), (7.0, 2.0), (-10.0, 2.6), (10.0, -2.6)]
TOP = 1.06


def pedestal_base(x, z):
    return [
        box([x - 0.35, 0.0, z - 0.35], [x + 0.35, 0.1, z + 0.35]),
        box([x - 0.25, 0.1, z - 0.25], [x + 0.25, 1.0, z + 0.25]),
        box([x - 0.3, 1.0, z - 0.3], [x + 0.3, TOP, z + 0.3]),
    ]


def pedestal_objects():
    (x1, z1), (x2, z2), (x3, z3), (x4, z4), (x5, z5), (x6, z6) = PEDESTALS
    vase = group("porcelain_vase", [
        cone([0, 0, 0], [0, 0.08, 0], 0.12, 0.07),
        sphere([0, 0.25, 0], 0.2, transform={"scale": [1.0, 1.1, 1.0]}),
        cyl([0, 0.4, 0], [0, 0.62, 0], 0.06),
        cone([0, 0.6, 0], [0, 0.68, 0], 0.06, 0.1),
    ], "porcelain", {"translate": [x3, TOP, z3]}, kind="union")
    glass_block = box([-0.18, 0.005, -0.18], [0.18, 0.36, 0.18], name="glass_block", material="glass",
                      transform={"translate": [x4, TOP, z4], "rotate_deg": [0.0, 25.0, 0.0]})
    lens = group("gilt_lens", [
        sphere([0.0, 0.0, -0.3], 0.4),
        sphere([0.0, 0.0, 0.3], 0.4),
    ], "gilt", {"translate": [x5, TOP + 0.27, z5], "rotate_deg": [0.0, 90.0, 0.0]}, kind="intersection")
    top = group("spinning_top", [
        cone([0, 0.22, 0], [0, 0, 0], 0.2),
        cyl([0, 0.22, 0], [0, 0.27, 0], 0.2),
        cyl([0, 0.27, 0], [0, 0.42, 0], 0.03),
        sphere([0, 0.44, 0], 0.035),
    ], "gilt", {"translate": [x6, TOP, z6], "rotate_deg": [0.0, 0.0, 12.0]}, kind="union")
    return [
        sphere([x1, TOP + 0.3, z1], 0.3, name="glass_sphere", material="glass"),
        sphere([x2, TOP + 0.3, z2], 0.3, name="chrome_sphere", material="chrome"),
        vase, glass_block, lens, top,
    ]


def pedestals():
    bases = [group("pedestal_%d" % (k + 1), pedestal_base(x, z)) for k, (x, z) in enumerate(PEDESTALS)]
    return group("pedestals", bases + pedestal_objects(), "stone")


def sculpture():
    plinth = group("sculpture_plinth", [
        cyl([0, 0, 0], [0, 0.4, 0], 1.1),
        cyl([0, 0.4, 0], [0, 0.6, 0], 0.9),
        disk([0, 0.3, 1.102], [0, 0, 1], 0.12, material="gilt"),
    ], "stone")
    rounded_cube = group("rounded_cube", [
        box([-0.35, -0.35, -0.35], [0.35, 0.35, 0.35]),
        sphere([0, 0, 0], 0.47),
    ], transform={"translate": [0.0, 1.05, 0.0], "rotate_deg": [35.0, 45.0, 0.0]}, kind="intersection")
    cross = group("cross", [
        cyl([-0.5, 0, 0], [0.5, 0, 0], 0.12),
        cyl([0, -0.5, 0], [0, 0.5, 0], 0.12),
        cyl([0, 0, -0.5], [0, 0, 0.5], 0.12),
    ], kind="union")
    cross_ball = group("cross_ball", [cross, sphere([0, 0, 0], 0.42)],
                       transform={"translate": [0.0, 1.8, 0.0], "rotate_deg": [0.0, 30.0, 20.0]},
                       kind="intersection")
    halo = group("halo_lens", [
        sphere([0, -0.6, 0], 0.7),
        sphere([0, 0.6, 0], 0.7),
    ], transform={"translate": [0.0, 2.35, 0.0], "rotate_deg": [90.0, 0.0, 0.0], "scale": [1.0, 1.0, 0.6]},
                 kind="intersection")
    feet = group("feet", [
        cone([0.45 * math.cos(math.radians(a)), 0.6, 0.45 * math.sin(math.radians(a))], [0, 1.05, 0], 0.12)
        for a in (90.0, 210.0, 330.0)
    ], kind="union")
    statue = group("sculpture", [feet, rounded_cube, cross_ball, halo], "bronze", kind="union")
    return [plinth, statue]


# ---------------------------------------------------------------------------------------
# Lights, cameras, annotations, the walk


def norm(v):
    n = math.sqrt(sum(c * c for c in v))
    return [c / n for c in v]


def lights():
    return [
        {"name": "sun", "type": "directional", "direction": v4(norm(SUN_DIR)), "color": [0.6, 0.57, 0.5]},
        {"name": "lamp_west", "type": "point", "position": [-5.0, 5.2, 1.0], "color": [0.22, 0.21, 0.2]},
        {"name": "lamp_east", "type": "point", "position": [5.0, 5.2, -1.0], "color": [0.22, 0.21, 0.2]},
    ]


def cam(eye, target, fov=50.0):
    return {"eye": v4(eye), "target": v4(target), "up": [0.0, 1.0, 0.0], "fov_y_deg": r4(fov)}


def views():
    return [
        {"name": "entrance", "camera": cam([11.2, 1.65, 0.0], [0.0, 1.6, 0.0], 55.0)},
        {"name": "sculpture", "camera": cam([3.2, 1.7, 2.4], [0.0, 1.4, 0.0], 45.0)},
        {"name": "north_gallery", "camera": cam([1.0, 1.65, -2.6], [-3.0, 2.3, -8.0], 50.0)},
        {"name": "skylight", "camera": cam([-2.5, 1.6, 2.8], [-7.0, 6.5, -1.0], 60.0)},
        {"name": "mirror", "camera": cam([7.5, 1.65, 2.5], [12.0, 2.2, 0.0], 50.0)},
    ]


def annotations():
    return [
        {"id": "note-1", "text": "Bronze sculpture: unions and intersections nested three deep.",
         "object": "sculpture", "view": "sculpture", "author": "curator", "created": "2024-03-18T10:20:00Z"},
        {"id": "note-2", "text": "Sunlight from the west skylight lands here.",
         "position": [-4.8, 0.0, 0.6], "view": "skylight", "author": "lighting", "created": "2024-03-18T11:05:00Z"},
        {"id": "note-3", "text": "Glass sphere: check refraction and total internal reflection at the rim.",
         "object": "glass_sphere", "author": "curator", "created": "2024-03-19T09:30:00Z"},
        {"id": "note-4", "text": "The mirror shows the whole hall; reflections go max_depth bounces deep.",
         "object": "mirror", "view": "mirror", "author": "lighting", "created": "2024-03-19T14:45:00Z"},
        {"id": "note-5", "text": "Move this painting one bay to the left?",
         "object": "painting_mondrian", "view": "north_gallery", "author": "visitor",
         "created": "2024-03-20T16:10:00+01:00"},
        {"id": "note-6", "text": "Lamp hangs here, under the coffers.",
         "position": [5.0, 5.2, -1.0], "author": "lighting", "created": "2024-03-21T08:00:00Z"},
    ]


# The walk: per-frame controls (frames, forward m/frame, right m/frame, turn right deg/frame,
# pitch up deg/frame), starting near the east end looking west down the hall.
WALK_START = ([9.6, EYE_HEIGHT, -1.0], 180.0, 0.0)  # eye, azimuth (deg, 180 = -x), pitch (deg)
WALK = [
    (15, 0.07, 0.0, 0.0, 0.0),     # walk forward
    (15, 0.04, 0.0, 2.0, 0.0),     # turn right, towards the north wall's paintings
    (10, 0.0, -0.05, 0.0, 0.6),    # step sideways to the left, look up a little
    (10, 0.02, 0.0, -2.2, -0.8),   # turn left, look slightly down
    (9, 0.07, 0.0, -1.0, 0.2),     # walk on, turning gently left
]
KEY_EVERY = 5
TARGET_DIST = 4.0


def direction(az, pitch):
    a, p = math.radians(az), math.radians(pitch)
    return [math.cos(a) * math.cos(p), math.sin(p), math.sin(a) * math.cos(p)]


def walk_states():
    eye, az, pitch = list(WALK_START[0]), WALK_START[1], WALK_START[2]
    states = [(list(eye), az, pitch)]
    for frames, fwd, right, turn, up in WALK:
        for _ in range(frames):
            az += turn
            pitch += up
            f = direction(az, 0.0)
            r = [-f[2], 0.0, f[0]]  # forward x up
            eye = [eye[0] + fwd * f[0] + right * r[0], eye[1], eye[2] + fwd * f[2] + right * r[2]]
            states.append((list(eye), az, pitch))
    assert len(states) == FRAMES, len(states)
    return states


def walk_path():
    states = walk_states()
    keys = []
    for fr in list(range(0, FRAMES, KEY_EVERY)) + [FRAMES - 1]:
        if keys and keys[-1]["frame"] == fr:
            continue
        eye, az, pitch = states[fr]
        target = add(eye, direction(az, pitch), TARGET_DIST)
        keys.append({"frame": fr, "eye": v4(eye), "target": v4(target)})
    return {"name": "walk", "keyframes": keys}


def interpolate(keys, frame):
    for a, b in zip(keys, keys[1:]):
        if a["frame"] <= frame <= b["frame"]:
            t = (frame - a["frame"]) / (b["frame"] - a["frame"])
            lerp = lambda p, q: [p[i] + (q[i] - p[i]) * t for i in range(3)]  # noqa: E731
            return lerp(a["eye"], b["eye"]), lerp(a["target"], b["target"])
    raise ValueError(frame)


def check_walk(path, scene_objects, scene_lights):
    keys = path["keyframes"]
    boxes = [(names, leaf_world_bounds(o, m)) for o, m, _, names in leaves(scene_objects)]
    samples = [f / 4.0 for f in range(4 * (FRAMES - 1) + 1)]
    worst_step, worst_turn, worst_clear = 0.0, 0.0, 1e9
    prev = None
    for f in samples:
        eye, target = interpolate(keys, f)
        assert -X + 0.5 < eye[0] < X - 0.5 and -Z + 0.5 < eye[2] < Z - 0.5, ("eye leaves the room", f, eye)
        assert 1.6 <= eye[1] <= 1.7, ("eye height", f, eye)
        for names, b in boxes:
            if b.hi[1] <= 0.01 or b.lo[1] >= H - 0.5:
                continue  # floor tiles and the ceiling
            # a walker 0.3 m wide standing on the floor, up to eye height + 0.15 m
            dx = max(b.lo[0] - eye[0], 0.0, eye[0] - b.hi[0])
            dz = max(b.lo[2] - eye[2], 0.0, eye[2] - b.hi[2])
            clear = math.hypot(dx, dz)
            if b.lo[1] < eye[1] + 0.15:
                worst_clear = min(worst_clear, clear)
                assert clear > 0.3, ("walker runs into", names, f, eye)
        if f == int(f):
            d = norm([target[i] - eye[i] for i in range(3)])
            if prev is not None:
                step = math.dist(eye, prev[0])
                turn = math.degrees(math.acos(max(-1.0, min(1.0, sum(a * b for a, b in zip(d, prev[1]))))))
                worst_step, worst_turn = max(worst_step, step), max(worst_turn, turn)
            prev = (eye, d)
    assert worst_step <= MAX_STEP + 1e-9, ("too fast", worst_step, MAX_STEP)
    assert worst_turn <= MAX_TURN + 1e-9, ("turns too fast", worst_turn, MAX_TURN)
    for light in scene_lights:
        if light["type"] == "point":
            p = light["position"]
            for names, b in boxes:
                assert b.distance_to(p) > 0.05, ("light inside", light["name"], names)
    return worst_step, worst_turn, worst_clear


def build():
    objects = [floor(), walls(), ceiling(), columns(), paintings_group(), mirror(), railings(), benches(),
               pedestals()] + sculpture()
    path = walk_path()
    first = path["keyframes"][0]
    scene = {
        "format": "irt-scene",
        "version": 1,
        "camera": {"eye": first["eye"], "target": first["target"], "up": [0.0, 1.0, 0.0], "fov_y_deg": 50.0},
        "views": views(),
        "settings": {"width": 1200, "height": 900, "epsilon": 0.1, "max_depth": 4,
                     "background": [0.55, 0.7, 0.9], "ambient": [0.06, 0.06, 0.07]},
        "textures": textures(),
        "materials": materials(),
        "lights": lights(),
        "objects": objects,
        "annotations": annotations(),
        "paths": [path],
    }
    return scene


def main():
    check_only = "--check" in sys.argv[1:]
    scene = build()
    count = sum(1 for _ in leaves(scene["objects"]))
    assert count > 1100, count
    step, turn, clear = check_walk(scene["paths"][0], scene["objects"], scene["lights"])
    text = dumps(scene)
    out = os.path.join(SCENES, "museum.json")
    tex = os.path.join(SCENES, "textures")
    if check_only:
        with open(out) as f:
            same = f.read() == text
        print("museum.json is %s" % ("up to date" if same else "STALE: re-run make_museum.py"))
        return 0 if same else 1
    paintings.write_all(tex)
    with open(out, "w") as f:
        f.write(text)
    print("wrote %s: %d primitives; walk: %d frames, max step %.3f m (limit %.3f), max turn %.2f deg "
          "(limit %.2f), min clearance %.2f m" % (out, count, FRAMES, step, MAX_STEP, turn, MAX_TURN, clear))
    return 0


if __name__ == "__main__":
    sys.exit(main())
