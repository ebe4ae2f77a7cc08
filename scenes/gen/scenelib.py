# SPDX-License-Identifier: MIT
"""Shared helpers for the scene generators (Python 3 standard library only).

- `dumps(scene)`: the stable text form of a scene. Floats are rounded to 4 decimals and
  printed by `repr`, short arrays and small objects stay on one line, keys keep the order
  they were inserted in. Re-running a generator therefore reproduces its file byte for byte.
- `write_png(path, width, height, rows)`: an 8-bit RGB PNG from rows of (r, g, b) floats
  in [0, 1], written with zlib at a fixed level so the bytes are stable too.
- `Box3`: axis-aligned boxes, and `leaf_bounds()` for the world box of a leaf primitive
  under its transform chain (used by the museum's camera-path check).
"""

import math
import struct
import zlib

INLINE_WIDTH = 120


def _num(x):
    if isinstance(x, bool):
        raise TypeError("booleans are not scene numbers")
    if isinstance(x, int):
        return str(x)
    r = round(float(x), 4)
    if r == 0.0:
        r = 0.0  # no "-0.0"
    if r == int(r) and abs(r) < 1e9:
        return "%d.0" % int(r)
    return repr(r)


def _inline(v):
    if isinstance(v, str):
        return _quote(v)
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return _num(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if v is None:
        return "null"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_inline(e) for e in v) + "]"
    if isinstance(v, dict):
        return "{" + ", ".join(_quote(k) + ": " + _inline(e) for k, e in v.items()) + "}"
    raise TypeError("cannot write %r" % (v,))


def _quote(s):
    out = ['"']
    for ch in s:
        if ch == '"':
            out.append('\\"')
        elif ch == "\\":
            out.append("\\\\")
        elif ch == "\n":
            out.append("\\n")
        elif ord(ch) < 0x20:
            out.append("\\u%04x" % ord(ch))
        else:
            out.append(ch)
    out.append('"')
    return "".join(out)


def _has_children_list(v):
    """Objects holding a list of objects (children, keyframes...) never go on one line."""
    if isinstance(v, dict):
        return any(isinstance(e, list) and any(isinstance(x, dict) for x in e) for e in v.values())
    return False


def _dump(v, indent, width_left):
    if isinstance(v, (list, tuple, dict)) and not _has_children_list(v):
        text = _inline(v)
        if len(text) <= width_left:
            return text
    pad = "  " * (indent + 1)
    end = "  " * indent
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = []
        for k, e in v.items():
            key = _quote(k) + ": "
            items.append(pad + key + _dump(e, indent + 1, INLINE_WIDTH - len(pad) - len(key)))
        return "{\n" + ",\n".join(items) + "\n" + end + "}"
    if isinstance(v, (list, tuple)):
        if not v:
            return "[]"
        items = [pad + _dump(e, indent + 1, INLINE_WIDTH - len(pad) - 1) for e in v]
        return "[\n" + ",\n".join(items) + "\n" + end + "]"
    return _inline(v)


def dumps(scene):
    return _dump(scene, 0, INLINE_WIDTH) + "\n"


def r4(x):
    """A number rounded as it will be written (so checks see what the file holds)."""
    return float(_num(x))


def v4(v):
    return [r4(c) for c in v]


# ---------------------------------------------------------------------------------------
# PNG


def write_png(path, width, height, rows):
    raw = bytearray()
    prior = bytes(3 * width)
    for row in rows:
        line = bytes(_byte(c) for px in row for c in px)
        assert len(line) == 3 * width
        raw.append(2)  # filter "Up": each byte minus the one above, compresses gradients well
        raw.extend((a - b) & 0xFF for a, b in zip(line, prior))
        prior = line
    assert len(raw) == height * (1 + 3 * width)

    def chunk(tag, data):
        c = struct.pack(">I", len(data)) + tag + data
        return c + struct.pack(">I", zlib.crc32(tag + data) & 0xFFFFFFFF)

    png = b"\x89PNG\r\n\x1a\n"
    png += chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8, 2, 0, 0, 0))
    png += chunk(b"IDAT", zlib.compress(bytes(raw), 9))
    png += chunk(b"IEND", b"")
    with open(path, "wb") as f:
        f.write(png)


def _byte(x):
    return max(0, min(255, int(round(x * 255.0))))


# ---------------------------------------------------------------------------------------
# Geometry: transforms and bounds (M = T * Rz * Ry * Rx * S, as the scene format says)


def mat_from_transform(t):
    if t is None:
        return identity()
    sx = t.get("scale", 1.0)
    s = [sx, sx, sx] if isinstance(sx, (int, float)) else list(sx)
    rx, ry, rz = [math.radians(a) for a in t.get("rotate_deg", [0.0, 0.0, 0.0])]
    tx, ty, tz = t.get("translate", [0.0, 0.0, 0.0])
    S = [[s[0], 0, 0, 0], [0, s[1], 0, 0], [0, 0, s[2], 0], [0, 0, 0, 1]]
    cx, sx_ = math.cos(rx), math.sin(rx)
    cy, sy = math.cos(ry), math.sin(ry)
    cz, sz = math.cos(rz), math.sin(rz)
    Rx = [[1, 0, 0, 0], [0, cx, -sx_, 0], [0, sx_, cx, 0], [0, 0, 0, 1]]
    Ry = [[cy, 0, sy, 0], [0, 1, 0, 0], [-sy, 0, cy, 0], [0, 0, 0, 1]]
    Rz = [[cz, -sz, 0, 0], [sz, cz, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]
    T = [[1, 0, 0, tx], [0, 1, 0, ty], [0, 0, 1, tz], [0, 0, 0, 1]]
    return matmul(T, matmul(Rz, matmul(Ry, matmul(Rx, S))))


def identity():
    return [[1.0 if i == j else 0.0 for j in range(4)] for i in range(4)]


def matmul(a, b):
    return [[sum(a[i][k] * b[k][j] for k in range(4)) for j in range(4)] for i in range(4)]


def xform_point(m, p):
    return [m[i][0] * p[0] + m[i][1] * p[1] + m[i][2] * p[2] + m[i][3] for i in range(3)]


class Box3:
    def __init__(self, lo, hi):
        self.lo = list(lo)
        self.hi = list(hi)

    @staticmethod
    def of_points(pts):
        return Box3([min(p[i] for p in pts) for i in range(3)], [max(p[i] for p in pts) for i in range(3)])

    def union(self, o):
        return Box3([min(a, b) for a, b in zip(self.lo, o.lo)], [max(a, b) for a, b in zip(self.hi, o.hi)])

    def transformed(self, m):
        corners = [[x, y, z] for x in (self.lo[0], self.hi[0]) for y in (self.lo[1], self.hi[1])
                   for z in (self.lo[2], self.hi[2])]
        return Box3.of_points([xform_point(m, c) for c in corners])

    def distance_to(self, p):
        d2 = 0.0
        for i in range(3):
            if p[i] < self.lo[i]:
                d2 += (self.lo[i] - p[i]) ** 2
            elif p[i] > self.hi[i]:
                d2 += (p[i] - self.hi[i]) ** 2
        return math.sqrt(d2)


def _sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def _len(a):
    return math.sqrt(a[0] ** 2 + a[1] ** 2 + a[2] ** 2)


def local_bounds(obj):
    """Object-space box of a leaf primitive (before its own transform)."""
    t = obj["type"]
    if t == "sphere":
        c, r = obj["center"], obj["radius"]
        return Box3([c[i] - r for i in range(3)], [c[i] + r for i in range(3)])
    if t == "box":
        return Box3(obj["min"], obj["max"])
    if t in ("cylinder", "cone"):
        b, tp = obj["base"], obj["top"]
        r = obj["radius"]
        rt = r if t == "cylinder" else obj.get("top_radius", 0.0)
        rr = max(r, rt)
        return Box3([min(b[i], tp[i]) - rr for i in range(3)], [max(b[i], tp[i]) + rr for i in range(3)])
    if t == "disk":
        c, r = obj["center"], obj["radius"]
        return Box3([c[i] - r for i in range(3)], [c[i] + r for i in range(3)])
    if t == "polygon":
        return Box3.of_points(obj["vertices"])
    raise ValueError("not a leaf: " + t)


def leaves(objects, m=None, material=None, path=()):
    """Yield (leaf object, world matrix, resolved material, ancestor names) for every leaf."""
    if m is None:
        m = identity()
    for o in objects:
        mm = matmul(m, mat_from_transform(o.get("transform")))
        mat = o.get("material", material)
        names = path + ((o.get("name"),) if o.get("name") else ())
        if o["type"] in ("union", "intersection", "group"):
            yield from leaves(o["children"], mm, mat, names)
        else:
            yield o, mm, mat, names


def leaf_world_bounds(obj, m):
    return local_bounds(obj).transformed(m)
