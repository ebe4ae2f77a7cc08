#!/usr/bin/env python3
# SPDX-License-Identifier: MIT
"""Validate irt scene files against the rules of the scene format (a Python mirror of the
C++ loader's checks, which remain the final judge).

Checks: known keys only (unknown keys are errors); value types and ranges; names unique
(objects, views, lights, annotations, paths) and resolved (materials, textures, views,
annotation objects); texture files exist and stay inside the scenes folder; every primitive
has a material on its ancestor chain; CSG children are solids and at least two; polygons
are planar and convex with at least 3 vertices; path frames strictly increase.
Prints the primitive count of each scene.

Usage: check_scenes.py [SCENE.json ...]   (default: every scenes/*.json, and checks that
make_museum.py reproduces museum.json byte for byte)
"""

import datetime
import glob
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCENES = os.path.dirname(HERE)

TOP_KEYS = {"format", "version", "camera", "views", "settings", "textures", "materials", "lights",
            "objects", "annotations", "paths"}
CAMERA_KEYS = {"eye", "target", "up", "fov_y_deg"}
SETTINGS_KEYS = {"width", "height", "epsilon", "max_depth", "background", "ambient"}
MATERIAL_KEYS = {"diffuse", "specular", "roughness", "reflect", "transmit", "ior", "texture"}
COMMON_OBJECT_KEYS = {"name", "material", "transform", "type"}
TYPE_KEYS = {
    "sphere": {"center", "radius"},
    "box": {"min", "max"},
    "cylinder": {"base", "top", "radius"},
    "cone": {"base", "top", "radius", "top_radius"},
    "disk": {"center", "normal", "radius"},
    "polygon": {"vertices"},
    "union": {"children"},
    "intersection": {"children"},
    "group": {"children"},
}
REQUIRED_TYPE_KEYS = {
    "sphere": {"center", "radius"}, "box": {"min", "max"}, "cylinder": {"base", "top", "radius"},
    "cone": {"base", "top", "radius"}, "disk": {"center", "normal", "radius"}, "polygon": {"vertices"},
    "union": {"children"}, "intersection": {"children"}, "group": {"children"},
}
SOLIDS = {"sphere", "box", "cylinder", "cone", "union", "intersection"}
PRIMITIVES = {"sphere", "box", "cylinder", "cone", "disk", "polygon"}


class Checker:
    def __init__(self, path):
        self.path = path
        self.dir = os.path.dirname(os.path.abspath(path))
        self.errors = []
        self.primitives = 0
        self.types = set()
        self.transformed = set()  # kinds of transform seen: rotate, nonuniform

    def err(self, where, msg):
        self.errors.append("%s: %s: %s" % (os.path.basename(self.path), where, msg))

    # -- value checks -------------------------------------------------------------------

    def keys(self, where, d, allowed, required=()):
        if not isinstance(d, dict):
            self.err(where, "must be an object")
            return False
        for k in d:
            if k not in allowed:
                self.err(where, "unknown key %r" % k)
        for k in required:
            if k not in d:
                self.err(where, "missing key %r" % k)
        return True

    def number(self, where, v, lo=None, hi=None, lo_open=False):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            self.err(where, "must be a finite number")
            return False
        if lo is not None and (v < lo or (lo_open and v == lo)):
            self.err(where, "must be %s %s" % (">" if lo_open else ">=", lo))
            return False
        if hi is not None and v > hi:
            self.err(where, "must be <= %s" % hi)
            return False
        return True

    def vec3(self, where, v, nonneg=False, nonzero=False):
        if not isinstance(v, list) or len(v) != 3:
            self.err(where, "must be an array of 3 numbers")
            return False
        ok = all(self.number("%s[%d]" % (where, i), c, 0.0 if nonneg else None) for i, c in enumerate(v))
        if ok and nonzero and all(c == 0 for c in v):
            self.err(where, "must not be zero")
            return False
        return ok

    def string(self, where, v):
        if not isinstance(v, str) or not v:
            self.err(where, "must be a non-empty string")
            return False
        return True

    # -- sections -----------------------------------------------------------------------

    def camera(self, where, c):
        if not self.keys(where, c, CAMERA_KEYS):
            return
        for k in ("eye", "target", "up"):
            if k in c:
                self.vec3(where + "." + k, c[k], nonzero=(k == "up"))
        if "fov_y_deg" in c:
            self.number(where + ".fov_y_deg", c["fov_y_deg"], 0.0, 179.0, lo_open=True)
        if "eye" in c and "target" in c and c["eye"] == c["target"]:
            self.err(where, "eye and target coincide")

    def run(self):
        try:
            with open(self.path) as f:
                scene = json.load(f)
        except (OSError, json.JSONDecodeError) as e:
            self.err("file", str(e))
            return self
        if not self.keys("top", scene, TOP_KEYS, ("format", "version")):
            return self
        if scene.get("format") != "irt-scene":
            self.err("format", 'must be "irt-scene"')
        if scene.get("version") != 1:
            self.err("version", "must be 1")
        if "camera" in scene:
            self.camera("camera", scene["camera"])
        self.view_names = set()
        for i, v in enumerate(scene.get("views", [])):
            w = "views[%d]" % i
            if self.keys(w, v, {"name", "camera"}, ("name", "camera")):
                if self.string(w + ".name", v.get("name")):
                    if v["name"] in self.view_names:
                        self.err(w, "duplicate view name %r" % v["name"])
                    self.view_names.add(v["name"])
                self.camera(w + ".camera", v.get("camera", {}))
        st = scene.get("settings", {})
        if self.keys("settings", st, SETTINGS_KEYS):
            for k in ("width", "height"):
                if k in st and (not isinstance(st[k], int) or isinstance(st[k], bool) or st[k] < 1):
                    self.err("settings." + k, "must be a positive integer")
            if "max_depth" in st and (not isinstance(st["max_depth"], int) or st["max_depth"] < 0):
                self.err("settings.max_depth", "must be an integer >= 0")
            if "epsilon" in st:
                self.number("settings.epsilon", st["epsilon"], 0.0, lo_open=True)
            for k in ("background", "ambient"):
                if k in st:
                    self.vec3("settings." + k, st[k], nonneg=True)
        self.textures = scene.get("textures", {})
        for name, t in self.textures.items():
            self.texture("textures.%s" % name, t)
        self.materials = scene.get("materials", {})
        for name, m in self.materials.items():
            self.material("materials.%s" % name, m)
        light_names = set()
        for i, light in enumerate(scene.get("lights", [])):
            self.light("lights[%d]" % i, light, light_names)
        self.object_names = set()
        for i, o in enumerate(scene.get("objects", [])):
            self.object("objects[%d]" % i, o, None, in_csg=False)
        ids = set()
        for i, a in enumerate(scene.get("annotations", [])):
            self.annotation("annotations[%d]" % i, a, ids)
        path_names = set()
        for i, p in enumerate(scene.get("paths", [])):
            self.path_("paths[%d]" % i, p, path_names)
        return self

    def texture(self, where, t):
        if not self.keys(where, t, {"file", "checker"}):
            return
        if ("file" in t) == ("checker" in t):
            self.err(where, "needs exactly one of 'file' or 'checker'")
            return
        if "file" in t:
            if not self.string(where + ".file", t["file"]):
                return
            if os.path.isabs(t["file"]):
                self.err(where + ".file", "must be relative to the scene file")
                return
            full = os.path.realpath(os.path.join(self.dir, t["file"]))
            if os.path.commonpath([full, os.path.realpath(self.dir)]) != os.path.realpath(self.dir):
                self.err(where + ".file", "leaves the scenes folder")
            elif not os.path.isfile(full):
                self.err(where + ".file", "no such file %s" % t["file"])
        else:
            c = t["checker"]
            if self.keys(where + ".checker", c, {"colors", "scale"}, ("colors",)):
                cols = c.get("colors")
                if not isinstance(cols, list) or len(cols) != 2:
                    self.err(where + ".checker.colors", "must hold 2 colours")
                else:
                    for k, col in enumerate(cols):
                        self.vec3("%s.checker.colors[%d]" % (where, k), col, nonneg=True)
                if "scale" in c:
                    self.number(where + ".checker.scale", c["scale"], 0.0, lo_open=True)

    def material(self, where, m):
        if not self.keys(where, m, MATERIAL_KEYS):
            return
        for k in ("diffuse", "specular", "reflect", "transmit"):
            if k in m:
                self.vec3(where + "." + k, m[k], nonneg=True)
        if "roughness" in m:
            self.number(where + ".roughness", m["roughness"], 0.0, lo_open=True)
        if "ior" in m:
            self.number(where + ".ior", m["ior"], 0.0, lo_open=True)
        if "texture" in m and m["texture"] not in self.textures:
            self.err(where + ".texture", "no texture named %r" % m["texture"])

    def light(self, where, light, names):
        if not isinstance(light, dict):
            self.err(where, "must be an object")
            return
        kind = light.get("type")
        allowed = {"name", "type", "color"} | ({"position", "falloff"} if kind == "point" else {"direction"})
        if not self.keys(where, light, allowed, ("name", "type")):
            return
        if self.string(where + ".name", light.get("name")):
            if light["name"] in names:
                self.err(where, "duplicate light name %r" % light["name"])
            names.add(light["name"])
        if kind == "point":
            if "position" not in light:
                self.err(where, "a point light needs 'position'")
            else:
                self.vec3(where + ".position", light["position"])
            if "falloff" in light and light["falloff"] not in ("none", "inverse_square"):
                self.err(where + ".falloff", 'must be "none" or "inverse_square"')
        elif kind == "directional":
            if "direction" in light:
                self.vec3(where + ".direction", light["direction"], nonzero=True)
        else:
            self.err(where + ".type", 'must be "point" or "directional"')
        if "color" in light:
            self.vec3(where + ".color", light["color"], nonneg=True)

    def transform(self, where, t):
        if not self.keys(where, t, {"translate", "rotate_deg", "scale"}):
            return
        if "translate" in t:
            self.vec3(where + ".translate", t["translate"])
        if "rotate_deg" in t and self.vec3(where + ".rotate_deg", t["rotate_deg"]):
            if any(t["rotate_deg"]):
                self.transformed.add("rotate")
        if "scale" in t:
            s = t["scale"]
            if isinstance(s, list):
                if self.vec3(where + ".scale", s) and any(c == 0 for c in s):
                    self.err(where + ".scale", "must not be zero")
                elif len(set(s)) > 1:
                    self.transformed.add("nonuniform")
            elif self.number(where + ".scale", s) and s == 0:
                self.err(where + ".scale", "must not be zero")

    def object(self, where, o, material, in_csg):
        if not isinstance(o, dict):
            self.err(where, "must be an object")
            return
        t = o.get("type")
        if t not in TYPE_KEYS:
            self.err(where + ".type", "unknown type %r" % (t,))
            return
        self.keys(where, o, COMMON_OBJECT_KEYS | TYPE_KEYS[t], REQUIRED_TYPE_KEYS[t])
        if "name" in o and self.string(where + ".name", o["name"]):
            if o["name"] in self.object_names:
                self.err(where, "duplicate object name %r" % o["name"])
            self.object_names.add(o["name"])
        if "material" in o:
            if o["material"] not in self.materials:
                self.err(where + ".material", "no material named %r" % o["material"])
            material = o["material"]
        if "transform" in o:
            self.transform(where + ".transform", o["transform"])
        if in_csg and t not in SOLIDS:
            self.err(where, "a %s cannot be a CSG child (only solids)" % t)
        self.types.add(t)
        if t in ("union", "intersection", "group"):
            kids = o.get("children")
            if not isinstance(kids, list):
                self.err(where + ".children", "must be an array")
                return
            if t != "group" and len(kids) < 2:
                self.err(where + ".children", "a %s needs at least 2 children" % t)
            for i, c in enumerate(kids):
                self.object("%s.children[%d]" % (where, i), c, material, in_csg=(t != "group"))
            return
        self.primitives += 1
        if material is None:
            self.err(where, "primitive with no material on its ancestor chain")
        if t == "sphere":
            self.vec3(where + ".center", o.get("center"))
            self.number(where + ".radius", o.get("radius"), 0.0, lo_open=True)
        elif t == "box":
            if self.vec3(where + ".min", o.get("min")) and self.vec3(where + ".max", o.get("max")):
                if any(a >= b for a, b in zip(o["min"], o["max"])):
                    self.err(where, "min must be below max on every axis")
        elif t in ("cylinder", "cone"):
            ok = self.vec3(where + ".base", o.get("base")) and self.vec3(where + ".top", o.get("top"))
            if ok and o["base"] == o["top"]:
                self.err(where, "base and top coincide")
            self.number(where + ".radius", o.get("radius"), 0.0, lo_open=True)
            if "top_radius" in o:
                self.number(where + ".top_radius", o["top_radius"], 0.0)
        elif t == "disk":
            self.vec3(where + ".center", o.get("center"))
            self.vec3(where + ".normal", o.get("normal"), nonzero=True)
            self.number(where + ".radius", o.get("radius"), 0.0, lo_open=True)
        elif t == "polygon":
            self.polygon(where, o.get("vertices"))

    def polygon(self, where, vs):
        if not isinstance(vs, list) or len(vs) < 3:
            self.err(where + ".vertices", "needs at least 3 vertices")
            return
        if not all(self.vec3("%s.vertices[%d]" % (where, i), v) for i, v in enumerate(vs)):
            return
        n = len(vs)
        sub = lambda a, b: [a[0] - b[0], a[1] - b[1], a[2] - b[2]]  # noqa: E731
        cross = lambda a, b: [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]  # noqa: E731
        dot = lambda a, b: a[0] * b[0] + a[1] * b[1] + a[2] * b[2]  # noqa: E731
        # Newell normal
        normal = [0.0, 0.0, 0.0]
        for i in range(n):
            normal = [normal[k] + c for k, c in enumerate(cross(vs[i], vs[(i + 1) % n]))]
        length = math.sqrt(dot(normal, normal))
        size = max(math.dist(vs[0], v) for v in vs)
        if length < 1e-12 or size == 0:
            self.err(where, "degenerate polygon")
            return
        normal = [c / length for c in normal]
        for i, v in enumerate(vs):
            if abs(dot(sub(v, vs[0]), normal)) > 1e-6 * max(1.0, size):
                self.err("%s.vertices[%d]" % (where, i), "not in the polygon's plane")
                return
        for i in range(n):
            a, b, c = vs[i], vs[(i + 1) % n], vs[(i + 2) % n]
            if math.dist(a, b) < 1e-9:
                self.err(where, "repeated vertex %d" % i)
                return
            if dot(cross(sub(b, a), sub(c, b)), normal) <= 1e-12 * size * size:
                self.err(where, "not convex (or collinear) at vertex %d" % ((i + 1) % n))
                return

    def annotation(self, where, a, ids):
        allowed = {"id", "text", "object", "position", "view", "author", "created"}
        if not self.keys(where, a, allowed, ("id", "text")):
            return
        if self.string(where + ".id", a.get("id")):
            if a["id"] in ids:
                self.err(where, "duplicate annotation id %r" % a["id"])
            ids.add(a["id"])
        if not isinstance(a.get("text"), str):
            self.err(where + ".text", "must be a string")
        if ("object" in a) == ("position" in a):
            self.err(where, "needs exactly one of 'object' or 'position'")
        if "object" in a and a["object"] not in self.object_names:
            self.err(where + ".object", "no object named %r" % a["object"])
        if "position" in a:
            self.vec3(where + ".position", a["position"])
        if "view" in a and a["view"] not in self.view_names:
            self.err(where + ".view", "no view named %r" % a["view"])
        if "author" in a and not isinstance(a["author"], str):
            self.err(where + ".author", "must be a string")
        if "created" in a:
            try:
                datetime.datetime.fromisoformat(a["created"])
            except (TypeError, ValueError):
                self.err(where + ".created", "not an ISO 8601 time: %r" % (a["created"],))

    def path_(self, where, p, names):
        if not self.keys(where, p, {"name", "keyframes"}, ("name", "keyframes")):
            return
        if self.string(where + ".name", p.get("name")):
            if p["name"] in names:
                self.err(where, "duplicate path name %r" % p["name"])
            names.add(p["name"])
        keys = p.get("keyframes")
        if not isinstance(keys, list) or not keys:
            self.err(where + ".keyframes", "must be a non-empty array")
            return
        last = None
        for i, k in enumerate(keys):
            w = "%s.keyframes[%d]" % (where, i)
            if not self.keys(w, k, {"frame", "eye", "target", "up"}, ("frame", "eye", "target")):
                continue
            if self.number(w + ".frame", k.get("frame")):
                if last is not None and k["frame"] <= last:
                    self.err(w + ".frame", "frames must increase strictly")
                last = k["frame"]
            self.vec3(w + ".eye", k.get("eye"))
            self.vec3(w + ".target", k.get("target"))
            if "up" in k:
                self.vec3(w + ".up", k["up"], nonzero=True)


def main(argv):
    paths = argv or sorted(glob.glob(os.path.join(SCENES, "*.json")))
    failed = False
    types, transforms = set(), set()
    for p in paths:
        c = Checker(p).run()
        for e in c.errors:
            print("ERROR " + e)
        failed |= bool(c.errors)
        print("%-16s %s: %d primitives" % (os.path.basename(p), "ok" if not c.errors else "FAILED", c.primitives))
        if os.path.basename(p) != "museum.json":
            types |= c.types
            transforms |= c.transformed
    if not argv:
        missing = (PRIMITIVES | {"union", "intersection", "group"}) - types
        if missing:
            print("ERROR feature scenes lack: %s" % ", ".join(sorted(missing)))
            failed = True
        if transforms != {"rotate", "nonuniform"}:
            print("ERROR feature scenes lack rotated or non-uniformly scaled objects")
            failed = True
        r = subprocess.run([sys.executable, os.path.join(HERE, "make_museum.py"), "--check"])
        failed |= r.returncode != 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
