#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Convert an irt scene (JSON, docs/scene-format.md) to POV-Ray 3.7 SDL, for timing the base
ray tracer against POV-Ray on the same scene.

Faithful where POV allows:
- Coordinates are copied unchanged. Our world is right-handed (y up); POV is left-handed,
  so the camera uses `right -x*W/H`, which POV's look_at keeps, giving the same, unmirrored
  image. The angle is the horizontal FOV derived from fov_y_deg and W/H.
- Transforms M = T*Rz*Ry*Rx*S become `scale, rotate x, rotate y, rotate z, translate` in that
  order (POV applies them as written; its rotation matrices equal ours numerically).
- sphere, box, cylinder, cone (base, r0, top, r1), disk (disc), polygon, union (merge when
  a leaf is transparent, so no inner surfaces show), intersection, group (a plain union).
- Point lights (inverse_square as fade_power 2 with a tiny fade_distance, which is 1/d^2 to
  within 1e-4/d^2), directional lights as `parallel` lights placed far up-light.
- Materials: pigment rho_d (transmit = mean k_t), finish { ambient 1 (global ambient_light =
  settings.ambient) diffuse 1 specular S roughness R reflection k_r }, interior { ior }.
  Ward sigma maps to POV roughness sigma^2/2 (same highlight width for small angles) and
  the highlight peak rho_s/(4 sigma^2) to POV's specular amount.
- Textures: checkers are POV checkers scaled to the primitive's (u,v) (exact on polygons;
  boxes use a 3D checker scaled to the box, exact up to a parity flip on max faces when
  the scale is odd); image maps use the scene format's (u,v) on polygons, the largest two
  faces of a box, and POV's spherical / cylindrical maps on spheres / cylinders.
  A texture colour multiplies rho_d exactly for checkers, and through `diffuse` (mean rho_d)
  for images.
- max_trace_level = max_depth + 1, adc_bailout 0 (trace every bounce, as we do).

Known differences: POV lets light through transparent objects in shadow rays (we don't),
POV's highlight is Phong-Blinn not Ward, and image texels are read as sRGB by POV.

Usage: json2pov.py SCENE.json [-o OUT.pov] [--view NAME]
"""

import argparse
import json
import math
import os
import sys

SOLIDS = {"sphere", "box", "cylinder", "cone", "union", "intersection"}


def fmt(x):
    s = "%.6g" % x
    return "0" if s in ("-0", "0") else s


def vec(v):
    return "<%s, %s, %s>" % (fmt(v[0]), fmt(v[1]), fmt(v[2]))


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def scale(a, s):
    return [a[0] * s, a[1] * s, a[2] * s]


def normalize(a):
    n = math.sqrt(dot(a, a))
    return scale(a, 1.0 / n)


def mean(c):
    return (c[0] + c[1] + c[2]) / 3.0


def matrix(x_axis, y_axis, z_axis, origin):
    """POV `matrix`: the images of x, y, z and the translation (POV uses row vectors)."""
    vals = list(x_axis) + list(y_axis) + list(z_axis) + list(origin)
    return "matrix <%s>" % ", ".join(fmt(v) for v in vals)


def basis_for(axis):
    """Two unit vectors perpendicular to axis, completing a basis (e1, axis, e2)."""
    a = normalize(axis)
    helper = [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 0.0, 1.0]
    e1 = normalize(cross(a, helper))
    e2 = cross(e1, a)
    return e1, a, e2


class Converter:
    def __init__(self, scene, scene_dir):
        self.scene = scene
        self.dir = scene_dir
        self.mats = scene.get("materials", {})
        self.texs = scene.get("textures", {})
        self.out = []

    # -- materials ----------------------------------------------------------------------

    def finish(self, m):
        parts = ["ambient 1", "diffuse 1"]
        spec = m.get("specular", [0.0, 0.0, 0.0])
        sigma = m.get("roughness", 0.1)
        if mean(spec) > 0.0:
            parts.append("specular %s roughness %s" % (fmt(mean(spec) / (4 * sigma * sigma)),
                                                        fmt(max(sigma * sigma / 2, 1e-4))))
        refl = m.get("reflect", [0.0, 0.0, 0.0])
        if max(refl) > 0.0:
            parts.append("reflection { rgb %s }" % vec(refl))
        return "finish { %s }" % " ".join(parts)

    def transmit(self, m):
        return mean(m.get("transmit", [0.0, 0.0, 0.0]))

    def declare_materials(self):
        for name in sorted(self.mats):
            m = self.mats[name]
            if m.get("texture"):
                continue  # mapped per primitive
            d = m.get("diffuse", [0.8, 0.8, 0.8])
            self.out.append("#declare M_%s = texture { pigment { rgbt <%s, %s, %s, %s> } %s }" % (
                name, fmt(d[0]), fmt(d[1]), fmt(d[2]), fmt(self.transmit(m)), self.finish(m)))
        self.out.append("")

    def interior(self, m):
        if self.transmit(m) > 0.0:
            return " interior { ior %s }" % fmt(m.get("ior", 1.5))
        return ""

    def texture_for(self, obj, mat_name):
        """The texture block for one leaf, in its object space (before its transform)."""
        m = self.mats[mat_name]
        tex_name = m.get("texture")
        if not tex_name:
            return "texture { M_%s }" % mat_name + self.interior(m)
        tex = self.texs[tex_name]
        d = m.get("diffuse", [0.8, 0.8, 0.8])
        t = self.transmit(m)
        mapping = self.uv_mapping(obj)
        if "checker" in tex:
            c0, c1 = tex["checker"]["colors"]
            s = tex["checker"].get("scale", 8.0)
            cols = ["rgbt <%s, %s, %s, %s>" % (fmt(c[0] * d[0]), fmt(c[1] * d[1]), fmt(c[2] * d[2]), fmt(t))
                    for c in (c0, c1)]
            if mapping[0] == "planar":
                # pattern (u*s, v*s, 0.5) -> (u, v, 0) -> surface
                place = "translate <0, 0, -0.5> scale %s %s" % (fmt(1.0 / s), mapping[1])
            elif mapping[0] == "box":
                ext = sub(obj["max"], obj["min"])
                diag = matrix([ext[0], 0, 0], [0, ext[1], 0], [0, 0, ext[2]], obj["min"])
                place = "translate <0.001, 0.001, 0.001> scale %s %s" % (fmt(1.0 / s), diag)
            else:
                place = None
            if place is not None:
                pig = "pigment { checker color %s color %s %s }" % (cols[0], cols[1], place)
            else:
                # (u, v) around the y axis of the map space: u = longitude, v = latitude
                # (sphere) or height (cylinder, cone), as a function pattern
                u = "(0.5 + atan2(z, x) / (2 * pi))"
                v = "(0.5 + asin(y / max(1e-9, sqrt(x*x + y*y + z*z))) / pi)" if mapping[0] == "spherical" else "y"
                pig = ("pigment { function { mod(floor(%s * %s) + floor(%s * %s) + 1000, 2) } "
                       "color_map { [0 color %s] [0.5 color %s] [0.5 color %s] [1 color %s] } %s }") % (
                    u, fmt(s), v, fmt(s), cols[0], cols[0], cols[1], cols[1], mapping[1])
            fin = self.finish(dict(m, diffuse=[1.0, 1.0, 1.0]))
        else:
            path = os.path.normpath(os.path.join(self.dir, tex["file"]))
            ext = os.path.splitext(path)[1].lower().lstrip(".")
            kind = {"jpg": "jpeg", "tif": "tiff"}.get(ext, ext)
            map_type = {"planar": 0, "box": 0, "spherical": 1, "cylindrical": 2}[mapping[0]]
            pig = 'pigment { image_map { %s "%s" map_type %d interpolate 2%s } %s }' % (
                kind, path, map_type, " transmit all %s" % fmt(t) if t > 0 else "", mapping[1])
            fin = self.finish(m).replace("diffuse 1", "diffuse %s" % fmt(mean(d)))
        return "texture { %s %s }" % (pig, fin) + self.interior(m)

    def uv_mapping(self, obj):
        """(kind, POV transform from the unit (u,v) square / map space to object space)."""
        t = obj["type"]
        if t == "polygon":
            vs = obj["vertices"]
            eu = normalize(sub(vs[1], vs[0]))
            n = normalize(cross(sub(vs[1], vs[0]), sub(vs[2], vs[0])))
            ev = cross(n, eu)
            us = [dot(sub(p, vs[0]), eu) for p in vs]
            vv = [dot(sub(p, vs[0]), ev) for p in vs]
            origin = [vs[0][i] + min(us) * eu[i] + min(vv) * ev[i] for i in range(3)]
            return "planar", matrix(scale(eu, max(us) - min(us)), scale(ev, max(vv) - min(vv)), n, origin)
        if t == "disk":
            e1, n, e2 = basis_for(obj["normal"])
            r = obj["radius"]
            origin = [obj["center"][i] - r * (e1[i] + e2[i]) for i in range(3)]
            return "planar", matrix(scale(e1, 2 * r), scale(e2, 2 * r), n, origin)
        if t == "box":
            lo, hi = obj["min"], obj["max"]
            ext = sub(hi, lo)
            thin = min(range(3), key=lambda i: ext[i])
            # the faces normal to `thin` are the largest; use their (u,v) (scene format):
            # +-x: (z, y), +-y: (x, z), +-z: (x, y)
            ua, va = {0: (2, 1), 1: (0, 2), 2: (0, 1)}[thin]
            axes = [[0.0] * 3 for _ in range(3)]
            axes[0][ua] = ext[ua]
            axes[1][va] = ext[va]
            axes[2][thin] = ext[thin]
            return "box", matrix(axes[0], axes[1], axes[2], lo)
        if t == "sphere":
            r, c = obj["radius"], obj["center"]
            return "spherical", "scale %s translate %s" % (fmt(r), vec(c))
        if t in ("cylinder", "cone"):
            e1, a, e2 = basis_for(sub(obj["top"], obj["base"]))
            length = math.sqrt(dot(sub(obj["top"], obj["base"]), sub(obj["top"], obj["base"])))
            return "cylindrical", matrix(e1, scale(a, length), e2, obj["base"])
        raise ValueError(t)

    # -- objects ------------------------------------------------------------------------

    def transform(self, t):
        if not t:
            return ""
        parts = []
        s = t.get("scale", 1.0)
        s = [s, s, s] if isinstance(s, (int, float)) else s
        if s != [1.0, 1.0, 1.0]:
            parts.append("scale %s" % vec(s))
        rx, ry, rz = t.get("rotate_deg", [0.0, 0.0, 0.0])
        if rx:
            parts.append("rotate <%s, 0, 0>" % fmt(rx))
        if ry:
            parts.append("rotate <0, %s, 0>" % fmt(ry))
        if rz:
            parts.append("rotate <0, 0, %s>" % fmt(rz))
        tr = t.get("translate", [0.0, 0.0, 0.0])
        if tr != [0.0, 0.0, 0.0]:
            parts.append("translate %s" % vec(tr))
        return " ".join(parts)

    def has_transparent_leaf(self, obj, mat):
        mat = obj.get("material", mat)
        if obj["type"] in ("union", "intersection", "group"):
            return any(self.has_transparent_leaf(c, mat) for c in obj["children"])
        return mat is not None and self.transmit(self.mats[mat]) > 0.0

    def emit(self, obj, mat, depth):
        mat = obj.get("material", mat)
        pad = "  " * depth
        t = obj["type"]
        comment = "  // %s" % obj["name"] if obj.get("name") else ""
        xf = self.transform(obj.get("transform"))
        if t in ("union", "intersection", "group"):
            kw = {"group": "union", "intersection": "intersection"}.get(t)
            if t == "union":
                kw = "merge" if self.has_transparent_leaf(obj, mat) else "union"
            self.out.append("%s%s {%s" % (pad, kw, comment))
            for c in obj["children"]:
                self.emit(c, mat, depth + 1)
            tail = []
            if t != "group" and mat and self.transmit(self.mats[mat]) > 0.0:
                tail.append(self.interior(self.mats[mat]).strip())
            if xf:
                tail.append(xf)
            if tail:
                self.out.append(pad + "  " + " ".join(tail))
            self.out.append(pad + "}")
            return
        if t == "sphere":
            geo = "sphere { %s, %s" % (vec(obj["center"]), fmt(obj["radius"]))
        elif t == "box":
            geo = "box { %s, %s" % (vec(obj["min"]), vec(obj["max"]))
        elif t == "cylinder":
            geo = "cylinder { %s, %s, %s" % (vec(obj["base"]), vec(obj["top"]), fmt(obj["radius"]))
        elif t == "cone":
            geo = "cone { %s, %s, %s, %s" % (vec(obj["base"]), fmt(obj["radius"]), vec(obj["top"]),
                                             fmt(obj.get("top_radius", 0.0)))
        elif t == "disk":
            geo = "disc { %s, %s, %s" % (vec(obj["center"]), vec(obj["normal"]), fmt(obj["radius"]))
        elif t == "polygon":
            vs = obj["vertices"]
            geo = "polygon { %d, %s" % (len(vs) + 1, ", ".join(vec(p) for p in vs + [vs[0]]))
        else:
            raise ValueError("unknown type " + t)
        line = "%s%s %s%s }%s" % (pad, geo, self.texture_for(obj, mat), " " + xf if xf else "", comment)
        self.out.append(line)

    # -- scene --------------------------------------------------------------------------

    def camera(self, view):
        cam = self.scene.get("camera", {})
        if view:
            matches = [v for v in self.scene.get("views", []) if v["name"] == view]
            if not matches:
                raise SystemExit("no view named %r" % view)
            cam = matches[0]["camera"]
        st = self.scene.get("settings", {})
        w, h = st.get("width", 640), st.get("height", 480)
        aspect = w / h
        fovy = cam.get("fov_y_deg", 45.0)
        hfov = 2 * math.degrees(math.atan(math.tan(math.radians(fovy) / 2) * aspect))
        up = cam.get("up", [0.0, 1.0, 0.0])
        self.out.append("camera { perspective location %s right -x*%s up y sky %s angle %s look_at %s }" % (
            vec(cam.get("eye", [0, 0, 5])), fmt(aspect), vec(up), fmt(hfov), vec(cam.get("target", [0, 0, 0]))))

    def lights(self):
        far = 1.0e4
        for light in self.scene.get("lights", []):
            c = light.get("color", [1.0, 1.0, 1.0])
            if light["type"] == "point":
                if light.get("falloff") == "inverse_square":
                    # 2 / (1 + (d/fd)^2) with fd = 0.01 -> 2e-4 / (1e-4 + d^2); scale by 5000
                    self.out.append("light_source { %s color rgb %s fade_distance 0.01 fade_power 2 }  // %s" % (
                        vec(light["position"]), vec(scale(c, 5000.0)), light["name"]))
                else:
                    self.out.append("light_source { %s color rgb %s }  // %s" % (
                        vec(light["position"]), vec(c), light["name"]))
            else:
                d = normalize(light.get("direction", [0.0, -1.0, 0.0]))
                self.out.append("light_source { %s color rgb %s parallel point_at <0, 0, 0> }  // %s" % (
                    vec(scale(d, -far)), vec(c), light["name"]))

    def convert(self, view=None, source=""):
        st = self.scene.get("settings", {})
        self.out += [
            "// Converted from %s by bench/povray/json2pov.py" % source,
            "#version 3.7;",
            "global_settings { assumed_gamma 1.0 max_trace_level %d adc_bailout 0 ambient_light rgb %s }" % (
                st.get("max_depth", 5) + 1, vec(st.get("ambient", [0.0, 0.0, 0.0]))),
            "background { rgb %s }" % vec(st.get("background", [0.0, 0.0, 0.0])),
        ]
        self.camera(view)
        self.lights()
        self.out.append("")
        self.declare_materials()
        for obj in self.scene.get("objects", []):
            self.emit(obj, None, 0)
        return "\n".join(self.out) + "\n"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("-o", "--output")
    ap.add_argument("--view", help="render this named view instead of the default camera")
    args = ap.parse_args(argv)
    with open(args.scene) as f:
        scene = json.load(f)
    text = Converter(scene, os.path.dirname(os.path.abspath(args.scene))).convert(args.view, os.path.basename(args.scene))
    if args.output:
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
