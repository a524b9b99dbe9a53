#!/usr/bin/env python3
"""Seeded random phong scenes for cross-validation against POV-Ray 3.7, and a campaign runner
that pushes any number of them through `phong validate`. A seed always gives the same scene
(Python's `random.Random(seed)`, stable across Python 3 releases). The scenes are small
(48×36 to 96×72, 1–3 samples) and built to be worth comparing: the camera framed on the
objects, lights 4.5–8 units from the origin and at least 1 unit from every surface, attenuation
scaled so no light is negligible. It does not judge a failure: that is `phong validate`'s report (docs/random-scenes.md).

Usage:
  random_scene.py --seed S [--out FILE.json]     one scene; JSON on stdout without --out, and
                                                 its one-line feature summary on stdout with it
  random_scene.py --seed S --features            only the feature summary
  random_scene.py --seed S --out FILE.json --validate PHONG [--report DIR]
                                                 write the scene, then run `PHONG validate` on it
                                                 (its output and exit status; used by ctest)
  random_scene.py --campaign 1-200 --dir OUT --phong PHONG [--batch 5] [--jobs 1] [--keep-passing]
                                                 write OUT/scenes/seedN.json for every seed, validate
                                                 them in batches of --batch scenes per `phong validate`,
                                                 --jobs batches at once; keep OUT/failed/seedN/ (the
                                                 report folder) of each failure, write OUT/summary.md,
                                                 end with the line "N passed, N failed"
  random_scene.py --reduce S --dir OUT --phong PHONG
                                                 shrink a failing seed's scene (one light, object or
                                                 transform step fewer, 1 sample, while one of the same
                                                 comparisons still fails): OUT/seedS-reduced.json and
                                                 its report OUT/seedS-reduced/
  … --without smooth-nonuniform,shadows,…      with --seed, --campaign or --reduce: take these
                                                 features out after generating (all else equal),
                                                 to see which one a failure belongs to
  random_scene.py --coverage 1-500               which seeds cover which features; a greedy
                                                 choice of seeds that together cover them all

Seeds are lists of integers and ranges: "7", "1-200", "3,8,20-25".
"""
import argparse
import json
import math
import os
import random
import re
import shutil
import subprocess
import sys
import time

# ---------------------------------------------------------------------------------------------
# Small vector and 3×3 matrix helpers (no numpy: the generator runs on a bare python3).


def add(a, b):
    return [a[0] + b[0], a[1] + b[1], a[2] + b[2]]


def sub(a, b):
    return [a[0] - b[0], a[1] - b[1], a[2] - b[2]]


def mul(a, k):
    return [a[0] * k, a[1] * k, a[2] * k]


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def length(a):
    return math.sqrt(dot(a, a))


def normalize(a):
    return mul(a, 1 / length(a))


def mat_mul(a, b):
    return [[sum(a[r][k] * b[k][c] for k in range(3)) for c in range(3)] for r in range(3)]


def mat_vec(m, v):
    return [dot(m[0], v), dot(m[1], v), dot(m[2], v)]


def det3(m):
    return dot(m[0], cross(m[1], m[2]))


IDENTITY = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]


def rotation(axis, degrees):
    """Right-handed rotation about `axis` (Rodrigues), as scenes/README.md defines it."""
    x, y, z = normalize(axis)
    t = math.radians(degrees)
    c, s = math.cos(t), math.sin(t)
    k = 1 - c
    return [[c + x * x * k, x * y * k - z * s, x * z * k + y * s],
            [y * x * k + z * s, c + y * y * k, y * z * k - x * s],
            [z * x * k - y * s, z * y * k + x * s, c + z * z * k]]


def step_affine(step):
    """(3×3 linear part, translation) of one transform step."""
    if "translate" in step:
        return IDENTITY, list(step["translate"])
    if "rotate" in step:
        return rotation(step["rotate"]["axis"], step["rotate"]["degrees"]), [0.0, 0.0, 0.0]
    if "scale" in step:
        s = step["scale"]
        s = [s, s, s] if isinstance(s, (int, float)) else s
        return [[s[0], 0, 0], [0, s[1], 0], [0, 0, s[2]]], [0.0, 0.0, 0.0]
    m = step["matrix"]
    return [row[:3] for row in m[:3]], [m[0][3], m[1][3], m[2][3]]


def composite(steps):
    """M = step_k · … · step_1 as (linear, translation)."""
    lin, tr = IDENTITY, [0.0, 0.0, 0.0]
    for step in steps:
        a, t = step_affine(step)
        lin, tr = mat_mul(a, lin), add(mat_vec(a, tr), t)
    return lin, tr


def is_similarity(lin, tol=1e-9):
    """True where the linear part is a rotation (or reflection) times a uniform scale."""
    mtm = [[sum(lin[k][r] * lin[k][c] for k in range(3)) for c in range(3)] for r in range(3)]
    s = (mtm[0][0] + mtm[1][1] + mtm[2][2]) / 3
    return all(abs(mtm[r][c] - (s if r == c else 0)) <= tol * s for r in range(3) for c in range(3))


# ---------------------------------------------------------------------------------------------
# The generator.

# Everything an object may occupy, in world units: inside the view of every camera below and
# clear of every light (lights are 4.5 or more units from the origin, above y = 1.9).
REGION_MIN = [-2.6, -1.25, -2.3]
REGION_MAX = [2.6, 1.7, 2.3]
FLOOR_Y = -1.3
WALL_Z = -3.0
ATTENUATIONS = ["none", "inverse_square", "windowed", "pov_fade"]


class Generator:
    def __init__(self, seed):
        self.seed = seed
        self.rng = random.Random(seed)
        self.bounds = []   # world-space bounding points of the placed objects (not the planes)

    def u(self, a, b, digits=3):
        return round(self.rng.uniform(a, b), digits)

    def chance(self, p):
        return self.rng.random() < p

    def colour(self, lo, hi, tint=0.35):
        """A colour with channels in [lo, hi], near grey or tinted."""
        if self.chance(0.5):
            g = self.rng.uniform(lo, hi)
            return [round(min(hi, max(lo, g * self.rng.uniform(1 - tint, 1 + tint))), 3) for _ in range(3)]
        return [self.u(lo, hi) for _ in range(3)]

    # -- scene parts ----------------------------------------------------------------------------

    def output(self):
        width = self.rng.choice([48, 64, 80, 96])
        return {"width": width, "height": width * 3 // 4, "samples": self.rng.choice([1, 1, 2, 2, 3])}

    def camera(self):
        az = math.radians(self.rng.uniform(-60, 60))
        el = math.radians(self.rng.uniform(12, 40))
        dist = self.rng.uniform(6.5, 9)
        look = [self.u(-0.3, 0.3), self.u(-0.3, 0.2), self.u(-0.3, 0.3)]
        pos = add(look, [dist * math.cos(el) * math.sin(az), dist * math.sin(el), dist * math.cos(el) * math.cos(az)])
        self.view = (az, el, dist, look)   # for frame(), once the objects are placed
        cam = {"type": "perspective" if self.chance(0.7) else "orthographic",
               "position": [round(x, 3) for x in pos], "look_at": look}
        cam["up"] = [0, 1, 0] if self.chance(0.8) else [self.u(-0.25, 0.25), 1, self.u(-0.25, 0.25)]
        if cam["type"] == "perspective":
            # The view's half height at the look-at point, 2.3 to 2.8 units (and 4:3 wide), holds
            # every slot; frame() narrows it to the objects placed.
            half = self.rng.uniform(2.3, 2.8)
            cam["fov"] = round(math.degrees(2 * math.atan(half / dist)), 2)
        else:
            cam["height"] = self.u(4.8, 5.8)
        return cam

    def frame(self, cam, aspect):
        """Aims the camera at the centre of the placed objects' bounds from the direction and
        distance drawn in camera(), and sizes the view so their bounding points, projected, fill
        1/1.05 to 1/1.35 of it: objects fill the frame rather than sit in a field of background."""
        pts = self.bounds
        lo = [min(p[k] for p in pts) for k in range(3)]
        hi = [max(p[k] for p in pts) for k in range(3)]
        az, el, dist, jitter = self.view
        look = [round((lo[k] + hi[k]) / 2 + 0.3 * jitter[k], 3) for k in range(3)]
        pos = [round(x, 3) for x in add(look, [dist * math.cos(el) * math.sin(az), dist * math.sin(el),
                                               dist * math.cos(el) * math.cos(az)])]
        cam["position"], cam["look_at"] = pos, look
        forward = normalize(sub(look, pos))
        right = normalize(cross(forward, cam["up"]))
        up = cross(right, forward)
        margin = self.rng.uniform(1.05, 1.35)
        if cam["type"] == "perspective":   # tangents of the half angles, vertical and horizontal/aspect
            ext = max(max(abs(dot(sub(p, pos), up)), abs(dot(sub(p, pos), right)) / aspect) / dot(sub(p, pos), forward)
                      for p in pts)
            cam["fov"] = round(math.degrees(2 * math.atan(min(ext * margin, 1.5))), 2)
        else:
            ext = max(max(abs(dot(sub(p, look), up)), abs(dot(sub(p, look), right)) / aspect) for p in pts)
            cam["height"] = round(2 * ext * margin, 3)

    def material(self):
        m = {"color": self.colour(0.1, 1.0)}
        if self.chance(0.85):
            m["ka"] = self.u(0.0, 0.3)
        if self.chance(0.85):
            m["kd"] = self.u(0.2, 0.9)
        r = self.rng.random()
        if r < 0.3:
            m["ks"] = 0
        elif r < 0.9:
            m["ks"] = self.u(0.1, 0.9)                 # else the default, 0
        r = self.rng.random()
        if r < 0.15:
            m["n"] = 0
        elif r < 0.35:
            m["n"] = self.u(200, 3000, 1)
        elif r < 0.9:
            m["n"] = self.u(1, 80, 2)                  # else the default, 40
        return m

    def lights(self, has_wall):
        count = self.rng.choice([1, 1, 2, 2, 3])
        lights = []
        share = 1 / math.sqrt(count)
        for i in range(count):
            base = mul(self.colour(0.5, 1.0, 0.2), share)
            if self.chance(0.72):
                while True:
                    az = self.rng.uniform(-math.pi, math.pi)
                    el = math.radians(self.rng.uniform(25, 75))
                    d = self.rng.uniform(4.5, 8)
                    pos = [d * math.cos(el) * math.sin(az), d * math.sin(el), d * math.cos(el) * math.cos(az)]
                    if not has_wall or pos[2] > WALL_Z + 1:
                        break
                light = {"type": "point", "position": [round(x, 3) for x in pos]}
                model = self.rng.choice(ATTENUATIONS)
                gain = 1.0
                if model == "inverse_square":
                    att = {"model": model}
                    if self.chance(0.3):
                        att["min_distance"] = self.u(0.2, 1.0)   # below every surface's distance
                    gain = d * d
                elif model == "windowed":
                    att = {"model": model, "radius": round(d * self.rng.uniform(1.15, 2.0), 3)}
                    if self.chance(0.7):
                        att["exponent"] = self.rng.choice([1, 2, 3, 4, self.u(0.5, 4)])
                    e = att.get("exponent", 2)
                    gain = 1 / (1 - (d / att["radius"]) ** e)
                elif model == "pov_fade":
                    att = {"model": model, "distance": round(d * self.rng.uniform(0.3, 1.0), 3)}
                    if self.chance(0.7):
                        att["power"] = self.rng.choice([0, 1, 2, 3, self.u(0.5, 3)])
                    gain = (1 + (d / att["distance"]) ** att.get("power", 2)) / 2
                else:
                    att = None
                if att is not None or self.chance(0.5):
                    light["attenuation"] = att if att is not None else {"model": "none"}
                light["intensity"] = [round(c * min(gain, 400), 4) for c in base]
            else:
                direction = [self.u(-1, 1), -self.u(0.4, 1.5), self.u(-1, 1)]
                light = {"type": "directional", "direction": direction,
                         "intensity": [round(c * 0.85, 4) for c in base]}
            if self.chance(0.75):
                light["shadows"] = self.chance(0.6)   # else the default, true
            light["name"] = f"light{i}-{light['type']}"
            lights.append(light)
        return lights

    def transform_steps(self):
        steps = []
        for _ in range(self.rng.choice([1, 1, 2, 2, 3, 4])):
            kind = self.rng.choice(["rotate", "rotate", "scale-uniform", "scale-nonuniform", "matrix", "translate"])
            if kind == "rotate":
                axis = [self.u(-1, 1), self.u(-1, 1), self.u(-1, 1)]
                if length(axis) < 0.2:
                    axis = [0, 1, 0]
                deg = self.rng.choice([90, -90, 180, self.u(-180, 180, 2)])
                steps.append({"rotate": {"axis": axis, "degrees": deg}})
            elif kind == "scale-uniform":
                s = self.u(0.7, 1.3)
                steps.append({"scale": s if self.chance(0.5) else [s, s, s]})
            elif kind == "scale-nonuniform":
                s = [self.u(0.55, 1.45) for _ in range(3)]
                if s[0] == s[1] == s[2]:
                    s[0] = round(s[0] * 1.2, 3)
                if self.chance(0.15):   # a mirror: a negative scale on one axis
                    s[self.rng.randrange(3)] *= -1
                steps.append({"scale": s})
            elif kind == "matrix":
                while True:
                    lin = [[(self.u(0.8, 1.2) if r == c else self.u(-0.35, 0.35)) for c in range(3)] for r in range(3)]
                    if abs(det3(lin)) > 0.3:
                        break
                t = [self.u(-0.3, 0.3) for _ in range(3)]
                steps.append({"matrix": [lin[0] + [t[0]], lin[1] + [t[1]], lin[2] + [t[2]], [0, 0, 0, 1]]})
            else:
                steps.append({"translate": [self.u(-0.3, 0.3) for _ in range(3)]})
        return steps

    # Object-space shapes, each about 0.35–0.7 units across its centre at the origin, and the
    # points that bound it (to keep the transformed shape inside REGION).

    def sphere(self):
        r = self.u(0.4, 0.8)
        c = [self.u(-0.1, 0.1) for _ in range(3)]
        bound = [add(c, [sx * r, sy * r, sz * r]) for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]
        return {"type": "sphere", "center": c, "radius": r}, bound

    def box(self):
        h = [self.u(0.25, 0.6) for _ in range(3)]
        o = [self.u(-0.1, 0.1) for _ in range(3)]
        lo, hi = [round(o[k] - h[k], 3) for k in range(3)], [round(o[k] + h[k], 3) for k in range(3)]
        bound = [[(lo, hi)[i >> k & 1][k] for k in range(3)] for i in range(8)]
        return {"type": "box", "min": lo, "max": hi}, bound

    def triangle(self):
        while True:
            v = [[self.u(-0.75, 0.75) for _ in range(3)] for _ in range(3)]
            if length(cross(sub(v[1], v[0]), sub(v[2], v[0]))) > 0.25:
                return {"type": "triangle", "vertices": v}, v

    def flat_mesh(self):
        kind = self.rng.choice(["octahedron", "tetrahedron", "icosahedron", "terrain"])
        s = self.u(0.45, 0.7)
        if kind == "octahedron":
            p = [[s, 0, 0], [-s, 0, 0], [0, s, 0], [0, -s, 0], [0, 0, s], [0, 0, -s]]
            f = [[0, 2, 4], [2, 1, 4], [1, 3, 4], [3, 0, 4], [2, 0, 5], [1, 2, 5], [3, 1, 5], [0, 3, 5]]
        elif kind == "tetrahedron":
            p = [[s, s, s], [s, -s, -s], [-s, s, -s], [-s, -s, s]]
            p = [mul(q, 0.75) for q in p]
            f = [[0, 1, 2], [0, 3, 1], [0, 2, 3], [1, 3, 2]]
        elif kind == "icosahedron":
            g = (1 + math.sqrt(5)) / 2
            k = s / math.sqrt(1 + g * g)
            p = [[-1, g, 0], [1, g, 0], [-1, -g, 0], [1, -g, 0], [0, -1, g], [0, 1, g], [0, -1, -g], [0, 1, -g],
                 [g, 0, -1], [g, 0, 1], [-g, 0, -1], [-g, 0, 1]]
            p = [mul(q, k) for q in p]
            f = [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11], [1, 5, 9], [5, 11, 4], [11, 10, 2],
                 [10, 7, 6], [7, 1, 8], [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9], [4, 9, 5],
                 [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]]
        else:   # a bumpy square patch, facing up
            n = self.rng.choice([3, 4, 5])
            p = [[(i / n * 2 - 1) * s * 1.2, self.u(-0.15, 0.15), (j / n * 2 - 1) * s * 1.2]
                 for j in range(n + 1) for i in range(n + 1)]
            f = []
            for j in range(n):
                for i in range(n):
                    a = j * (n + 1) + i
                    f += [[a, a + n + 1, a + 1], [a + 1, a + n + 1, a + n + 2]]
        p = [[round(x, 4) for x in q] for q in p]
        return {"type": "mesh", "positions": p, "indices": f}, p

    def smooth_mesh(self):
        kind = self.rng.choice(["sphere", "torus", "wave"])
        if kind == "sphere":   # a UV sphere (poles as single vertices), normals = radial
            r = self.u(0.4, 0.7)
            nlat, nlon = self.rng.choice([5, 6, 8]), self.rng.choice([6, 8, 12])
            normals = [[0, 1, 0]]
            for i in range(1, nlat):
                th = math.pi * i / nlat
                for j in range(nlon):
                    ph = 2 * math.pi * j / nlon
                    normals.append([math.sin(th) * math.cos(ph), math.cos(th), math.sin(th) * math.sin(ph)])
            normals.append([0, -1, 0])
            p = [mul(q, r) for q in normals]
            f = []
            ring = lambda i, j: 1 + (i - 1) * nlon + j % nlon
            for j in range(nlon):
                f.append([0, ring(1, j + 1), ring(1, j)])
                f.append([len(p) - 1, ring(nlat - 1, j), ring(nlat - 1, j + 1)])
            for i in range(1, nlat - 1):
                for j in range(nlon):
                    a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
                    f += [[a, b, d], [a, d, c]]
        elif kind == "torus":
            big, small = self.u(0.38, 0.5), self.u(0.12, 0.22)
            nu, nv = self.rng.choice([8, 12, 16]), self.rng.choice([6, 8])
            p, normals, f = [], [], []
            for i in range(nu):
                u = 2 * math.pi * i / nu
                for j in range(nv):
                    v = 2 * math.pi * j / nv
                    nrm = [math.cos(v) * math.cos(u), math.sin(v), math.cos(v) * math.sin(u)]
                    normals.append(nrm)
                    p.append([big * math.cos(u) + small * nrm[0], small * nrm[1], big * math.sin(u) + small * nrm[2]])
            for i in range(nu):
                for j in range(nv):
                    a, b = i * nv + j, ((i + 1) % nu) * nv + j
                    c, d = i * nv + (j + 1) % nv, ((i + 1) % nu) * nv + (j + 1) % nv
                    f += [[a, c, b], [b, c, d]]
        else:   # a height field y = a·sin(kx)·cos(kz) with its exact normals
            s, amp, k = self.u(0.5, 0.75), self.u(0.08, 0.2), self.u(2.5, 5)
            n = self.rng.choice([6, 8])
            p, normals, f = [], [], []
            for j in range(n + 1):
                for i in range(n + 1):
                    x, z = (i / n * 2 - 1) * s, (j / n * 2 - 1) * s
                    p.append([x, amp * math.sin(k * x) * math.cos(k * z), z])
                    normals.append(normalize([-amp * k * math.cos(k * x) * math.cos(k * z), 1,
                                              amp * k * math.sin(k * x) * math.sin(k * z)]))
            for j in range(n):
                for i in range(n):
                    a = j * (n + 1) + i
                    f += [[a, a + n + 1, a + 1], [a + 1, a + n + 1, a + n + 2]]
        p = [[round(x, 5) for x in q] for q in p]
        normals = [[round(x, 5) for x in q] for q in normals]
        return {"type": "mesh", "positions": p, "indices": f, "normals": normals}, p

    def placed(self, shape, slot):
        """The shape at `slot`: with a random transform list (ending with the move to the slot)
        where one keeps it inside REGION, else moved there directly."""
        obj, bound = shape
        if self.chance(0.65):
            for _ in range(20):
                steps = self.transform_steps() + [{"translate": slot}]
                lin, tr = composite(steps)
                world = [add(mat_vec(lin, q), tr) for q in bound]
                if all(REGION_MIN[k] <= w[k] <= REGION_MAX[k] for w in world for k in range(3)):
                    obj["transform"] = steps
                    self.bounds += world
                    return obj
        offset = slot
        self.bounds += [add(q, slot) for q in bound]
        if obj["type"] == "sphere":
            obj["center"] = [round(c + o, 4) for c, o in zip(obj["center"], offset)]
        elif obj["type"] == "box":
            obj["min"] = [round(c + o, 4) for c, o in zip(obj["min"], offset)]
            obj["max"] = [round(c + o, 4) for c, o in zip(obj["max"], offset)]
        elif obj["type"] == "triangle":
            obj["vertices"] = [[round(c + o, 4) for c, o in zip(v, offset)] for v in obj["vertices"]]
        else:
            obj["positions"] = [[round(c + o, 5) for c, o in zip(v, offset)] for v in obj["positions"]]
        return obj

    def scene(self):
        rng = self.rng
        scene = {"format": "phong-scene", "version": 1}
        scene["output"] = self.output()
        scene["camera"] = self.camera()
        r = rng.random()
        scene["ambient"] = [0, 0, 0] if r < 0.1 else self.colour(0.1, 1.0, 0.5)
        r = rng.random()
        scene["background"] = ([0, 0, 0] if r < 0.3 else self.colour(0.3, 0.9) if r < 0.4
                               else self.colour(0.0, 0.25))
        names = [f"m{i}" for i in range(rng.choice([1, 2, 3]))]
        scene["materials"] = {name: self.material() for name in names}
        has_floor, has_wall = self.chance(0.65), self.chance(0.15)
        scene["lights"] = self.lights(has_wall)
        objects = []
        if has_floor:
            floor = {"type": "plane", "name": "floor", "point": [0, FLOOR_Y, 0], "normal": [0, 1, 0]}
            if self.chance(0.2):
                floor["normal"] = [self.u(-0.12, 0.12), 1, self.u(-0.12, 0.12)]
            elif self.chance(0.15):
                floor["point"] = [0, 0, 0]
                floor["transform"] = [{"rotate": {"axis": [0, 1, 0], "degrees": self.u(0, 90, 1)}},
                                      {"translate": [0, FLOOR_Y, 0]}]
            objects.append(floor)
        if has_wall:
            objects.append({"type": "plane", "name": "wall", "point": [0, 0, WALL_Z], "normal": [0, 0, 1]})
        slots = [[x, 0, z] for x in (-1.6, 0, 1.6) for z in (-0.9, 0.9)]
        rng.shuffle(slots)
        makers = [self.sphere, self.box, self.triangle, self.flat_mesh, self.smooth_mesh]
        for k in range(rng.choice([2, 3, 3, 4, 5])):
            slot = [round(slots[k][0] + self.u(-0.25, 0.25), 3), self.u(-0.35, 0.4),
                    round(slots[k][2] + self.u(-0.25, 0.25), 3)]
            obj = self.placed(rng.choice(makers)(), slot)
            kind = obj["type"] if obj["type"] != "mesh" else "mesh-smooth" if "normals" in obj else "mesh-flat"
            ordered = {"type": obj.pop("type"), "name": f"o{len(objects)}-{kind}"}
            ordered.update(obj)
            objects.append(ordered)
        for obj in objects:
            if rng.random() < 0.25:
                obj["material"] = self.material()
            else:
                obj["material"] = rng.choice(names)
        scene["objects"] = objects
        self.frame(scene["camera"], scene["output"]["width"] / scene["output"]["height"])
        scene["description"] = f"random_scene.py --seed {self.seed}: " + summary(scene)
        # Conventional key order: the description after the header.
        order = ["format", "version", "description", "output", "camera", "ambient", "background", "materials",
                 "lights", "objects"]
        return {k: scene[k] for k in order}


# ---------------------------------------------------------------------------------------------
# Features: what a scene exercises, read back from the scene itself.

ALL_FEATURES = (
    ["sphere", "plane", "box", "triangle", "mesh-flat", "mesh-smooth"]
    + ["translate", "rotate", "scale-uniform", "scale-nonuniform", "matrix"]
    + ["point", "directional"]
    + ["att-" + a for a in ATTENUATIONS]
    + ["shadows-on", "shadows-off", "shadows-mixed"]
    + ["perspective", "orthographic", "samples1", "samples2", "samples3"]
    + ["ks0", "ks+", "n0", "n-large", "ambient-colour", "ambient-zero", "background-colour"])

# Combinations that are known to fail today (docs/random-scenes.md), reported but not counted
# as coverage.
HAZARDS = ["smooth-nonuniform"]


def features(scene):
    """The set of feature tokens of ALL_FEATURES (and HAZARDS) the scene exercises."""
    f = set()
    mats = scene.get("materials", {})
    used = []
    for obj in scene["objects"]:
        t = obj["type"]
        f.add(t if t != "mesh" else "mesh-smooth" if obj.get("normals") else "mesh-flat")
        steps = obj.get("transform", [])
        for s in steps:
            if "scale" in s:
                v = s["scale"]
                f.add("scale-uniform" if isinstance(v, (int, float)) or v[0] == v[1] == v[2] else "scale-nonuniform")
            else:
                f.add(next(iter(s)))
        if t == "mesh" and obj.get("normals") and steps and not is_similarity(composite(steps)[0], 1e-6):
            f.add("smooth-nonuniform")
        used.append(obj["material"] if isinstance(obj["material"], dict) else mats[obj["material"]])
    for m in used:
        f.add("ks0" if m.get("ks", 0) == 0 else "ks+")
        if m.get("ks", 0) > 0:
            n = m.get("n", 40)
            if n == 0:
                f.add("n0")
            elif n >= 200:
                f.add("n-large")
    shadows = set()
    for light in scene["lights"]:
        f.add(light["type"])
        if light["type"] == "point":
            f.add("att-" + light.get("attenuation", {}).get("model", "none"))
        shadows.add(light.get("shadows", True))
    f.update("shadows-on" if s else "shadows-off" for s in shadows)
    if len(shadows) == 2:
        f.add("shadows-mixed")
    f.add(scene["camera"].get("type", "perspective"))
    f.add(f"samples{scene['output'].get('samples', 1)}")
    amb = scene.get("ambient", [1, 1, 1])
    if amb == [0, 0, 0]:
        f.add("ambient-zero")
    elif len(set(amb)) > 1:
        f.add("ambient-colour")
    if scene.get("background", [0, 0, 0]) != [0, 0, 0]:
        f.add("background-colour")
    return f


def summary(scene):
    """One line: image, camera, objects, transforms, lights, materials."""
    out, cam = scene["output"], scene["camera"]
    objs = []
    for obj in scene["objects"]:
        t = obj["type"] if obj["type"] != "mesh" else "mesh-smooth" if obj.get("normals") else "mesh-flat"
        steps = []
        for s in obj.get("transform", []):
            k = next(iter(s))
            if k == "scale":
                v = s["scale"]
                k = "scale-uni" if isinstance(v, (int, float)) or v[0] == v[1] == v[2] else "scale-nonuni"
            steps.append(k)
        objs.append(t + ("[" + ",".join(steps) + "]" if steps else ""))
    lights = []
    for light in scene["lights"]:
        s = light["type"]
        if s == "point":
            s += ":" + light.get("attenuation", {}).get("model", "none")
        s += ":" + ("shadows" if light.get("shadows", True) else "noshadows")
        lights.append(s)
    f = features(scene)
    mats = [t for t in ["ks0", "ks+", "n0", "n-large"] if t in f]
    extra = [t for t in ["ambient-colour", "ambient-zero", "background-colour"] + HAZARDS if t in f]
    return (f"{out['width']}x{out['height']} samples{out.get('samples', 1)} {cam.get('type', 'perspective')} | "
            f"objects {' '.join(objs)} | lights {' '.join(lights)} | materials {' '.join(mats)}"
            + (" | " + " ".join(extra) if extra else ""))


# ---------------------------------------------------------------------------------------------
# Output.


def dumps(value, indent=0):
    """JSON with objects one key a line and arrays of numbers (and of short arrays) inline."""
    pad = "  " * indent
    if isinstance(value, dict):
        if not value:
            return "{}"
        items = [f'{pad}  {json.dumps(k)}: {dumps(v, indent + 1)}' for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, list):
        if all(not isinstance(v, (dict, list)) for v in value):
            return "[" + ", ".join(json.dumps(v) for v in value) + "]"
        if all(isinstance(v, list) and all(not isinstance(x, (dict, list)) for x in v) for v in value):
            rows, line = [], []
            for v in value:
                line.append(dumps(v))
                if sum(len(x) + 2 for x in line) > 90:
                    rows.append(", ".join(line))
                    line = []
            if line:
                rows.append(", ".join(line))
            if len(rows) == 1:
                return "[" + rows[0] + "]"
            return "[\n" + ",\n".join(pad + "  " + r for r in rows) + "\n" + pad + "]"
        return "[\n" + ",\n".join(pad + "  " + dumps(v, indent + 1) for v in value) + "\n" + pad + "]"
    return json.dumps(value)


# --without: features taken out after generation, for diagnosis; the rest of the scene (every
# random draw) is unchanged, so a failure that goes away is that feature's.
WITHOUT_CHOICES = {
    "smooth-nonuniform": "smooth meshes under a transform that is not a similarity lose their normals (flat)",
    "smooth": "every smooth mesh loses its normals (flat)",
    "shadows": "every light has shadows false",
    "samples": "samples 1",
}
WITHOUT = []


def without(scene, what):
    for obj in scene["objects"]:
        if obj["type"] == "mesh" and "normals" in obj:
            if what == "smooth" or (what == "smooth-nonuniform" and obj.get("transform")
                                    and not is_similarity(composite(obj["transform"])[0], 1e-6)):
                del obj["normals"]
                obj["name"] = obj["name"].replace("smooth", "flattened")
    if what == "shadows":
        for light in scene["lights"]:
            light["shadows"] = False
    if what == "samples":
        scene["output"]["samples"] = 1


def generate(seed):
    scene = Generator(seed).scene()
    if WITHOUT:
        for what in WITHOUT:
            without(scene, what)
        scene["description"] = (f"random_scene.py --seed {seed} --without {','.join(WITHOUT)}: " + summary(scene))
    return scene


def write_scene(seed, path):
    scene = generate(seed)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as out:
        out.write(dumps(scene) + "\n")
    os.replace(tmp, path)
    return scene


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        part = part.strip()
        m = re.fullmatch(r"(-?\d+)(?:-(\d+))?", part)
        if not m:
            raise argparse.ArgumentTypeError(f"bad seed list {text!r}: expected e.g. 7, 1-200 or 3,8,20-25")
        lo = int(m.group(1))
        hi = int(m.group(2)) if m.group(2) else lo
        seeds.extend(range(lo, hi + 1))
    return seeds


# ---------------------------------------------------------------------------------------------
# The campaign.


def failing_comparisons(report_dir):
    """([(comparison, max LSB, [x, y], tolerance)] of what failed in report.json (a pixel class
    over its limit as ("<class> pixels", % of the image, [-1, -1], limit %)), the silhouette
    share, the error text or None)."""
    try:
        with open(os.path.join(report_dir, "report.json"), encoding="utf-8") as f:
            r = json.load(f)
    except (OSError, ValueError):
        return [], None, "no report.json"
    fails = []
    for c in r.get("classes", []):
        if not c.get("passed", True):
            fails.append((f"{c.get('pixel_class', '?')} pixels", 100 * c.get("fraction", float("nan")), [-1, -1],
                          100 * c.get("limit", float("nan"))))
    if not r.get("classes") and r.get("silhouette_fraction", 0) > r.get("max_silhouette_fraction", 0.001):
        fails.append(("silhouette pixels", 100 * r["silhouette_fraction"], [-1, -1],
                      100 * r.get("max_silhouette_fraction", 0.001)))
    for c in r.get("comparisons", []):
        if c.get("passed", True):
            continue
        stats = c.get("interior", c.get("stats", {}))
        fails.append((c.get("name", "?"), stats.get("max_lsb", float("nan")), (stats.get("max_at") or [-1, -1])[:2],
                      c.get("tolerance_lsb", float("nan"))))
    return fails, r.get("silhouette_fraction"), r.get("error") or None


def describe_fails(fails):
    return "; ".join(f"{n} {m:.3f}{' %' if n.endswith('pixels') else ' LSB'}"
                     + (f" at ({a[0]}, {a[1]})" if a[0] >= 0 else "") + f" (tolerance {t:.2f})"
                     for n, m, a, t in fails)


def run_batch(phong, scenes, report_dir, log_stem):
    """Starts `phong validate` on a batch; returns the process."""
    os.makedirs(report_dir, exist_ok=True)
    out = open(log_stem + ".out", "w", encoding="utf-8")
    err = open(log_stem + ".err", "w", encoding="utf-8")
    cmd = [phong, "validate", *scenes, "--report", report_dir, "--threads", "1"]
    return subprocess.Popen(cmd, stdout=out, stderr=err), out, err


def campaign(args):
    seeds = args.campaign
    top = os.path.abspath(args.dir)
    dirs = {k: os.path.join(top, k) for k in ("scenes", "failed", "passed", "work", "logs")}
    for k in ("scenes", "failed", "work", "logs"):
        os.makedirs(dirs[k], exist_ok=True)
    phong = os.path.abspath(args.phong)
    # Write every scene first: a generator error stops the campaign before anything runs.
    feats = {}
    for s in seeds:
        scene = write_scene(s, os.path.join(dirs["scenes"], f"seed{s}.json"))
        feats[s] = summary(scene)
    batches = [seeds[i:i + args.batch] for i in range(0, len(seeds), args.batch)]
    results = {}   # seed -> (status, [failing comparisons], silhouette, error)
    running = []
    started = time.time()
    pending = [(f"batch{i}", b) for i, b in enumerate(batches)]

    def collect(index, batch, proc, out, err):
        out.close()
        err.close()
        with open(os.path.join(dirs["logs"], f"{index}.out"), encoding="utf-8") as f:
            text = f.read()
        work = os.path.join(dirs["work"], index)
        for s in batch:
            m = re.search(rf"^(PASS|FAIL|ERROR) seed{s}:", text, re.M)
            status = m.group(1) if m else "ERROR"
            rep = os.path.join(work, f"seed{s}")
            fails, sil, error = failing_comparisons(rep) if os.path.isdir(rep) else ([], None, "no report folder")
            if status != "PASS" and not fails and error is None and not m:
                error = f"no result line (phong validate exited {proc.returncode}; logs/{index}.err)"
            results[s] = (status, fails, sil, error)
            keep = dirs["failed"] if status != "PASS" else dirs["passed"] if args.keep_passing else None
            if keep and os.path.isdir(rep):
                os.makedirs(keep, exist_ok=True)
                dest = os.path.join(keep, f"seed{s}")
                shutil.rmtree(dest, ignore_errors=True)
                shutil.move(rep, dest)
            line = f"{status} seed{s}"
            if fails:
                line += ": " + describe_fails(fails)
            elif error:
                line += ": " + error.strip().splitlines()[0]
            print(line, flush=True)
        shutil.rmtree(work, ignore_errors=True)

    while pending or running:
        while pending and len(running) < args.jobs:
            index, batch = pending.pop(0)
            scenes = [os.path.join(dirs["scenes"], f"seed{s}.json") for s in batch]
            proc, out, err = run_batch(phong, scenes, os.path.join(dirs["work"], index),
                                       os.path.join(dirs["logs"], index))
            running.append((index, batch, proc, out, err))
        time.sleep(0.2)
        for item in list(running):
            if item[2].poll() is not None:
                running.remove(item)
                collect(*item)
    # A scene that could not be validated at all (POV-Ray failing to start under load: "Timed
    # out waiting for worker thread startup") is run once more, on its own.
    retry = [s for s in seeds if results[s][3] and not results[s][1]]
    if retry:
        print(f"retrying {len(retry)} seed(s) that could not be validated: {' '.join(map(str, retry))}", flush=True)
        for k, s in enumerate(retry):
            index = f"retry{k}"
            scene = os.path.join(dirs["scenes"], f"seed{s}.json")
            shutil.rmtree(os.path.join(dirs["failed"], f"seed{s}"), ignore_errors=True)
            proc, out, err = run_batch(phong, [scene], os.path.join(dirs["work"], index),
                                       os.path.join(dirs["logs"], index))
            proc.wait()
            collect(index, [s], proc, out, err)
    shutil.rmtree(dirs["work"], ignore_errors=True)
    passed = sorted(s for s, r in results.items() if r[0] == "PASS")
    failed = sorted(s for s, r in results.items() if r[0] != "PASS")
    write_summary(os.path.join(top, "summary.md"), seeds, results, feats, time.time() - started, phong)
    print(f"summary: {os.path.join(top, 'summary.md')}")
    errors = sum(1 for s in failed if results[s][0] == "ERROR")
    if errors:
        print(f"{errors} of the failed could not be validated (ERROR)")
    print(f"{len(passed)} passed, {len(failed)} failed")
    return 0 if not failed else 1


def write_summary(path, seeds, results, feats, seconds, phong):
    lines = ["# Random-scene campaign", "",
             f"{len(seeds)} seeds ({seeds[0]}–{seeds[-1]}) through `{phong} validate`, {seconds:.0f} s.", "",
             "| seed | result | failing comparisons (max LSB at pixel, tolerance) | silhouette % | scene |",
             "|---|---|---|---|---|"]
    for s in seeds:
        status, fails, sil, error = results.get(s, ("ERROR", [], None, "not run"))
        what = describe_fails(fails) or (error or "").replace("\n", " ").replace("|", "/")[:300]
        sil_text = f"{100 * sil:.3f}" if isinstance(sil, (int, float)) else ""
        link = f"[report](failed/seed{s}/report.md)" if status != "PASS" else ""
        lines.append(f"| {s} | {status} {link} | {what} | {sil_text} | {feats[s]} |")
    passed = sum(1 for r in results.values() if r[0] == "PASS")
    lines += ["", f"{passed} passed, {len(results) - passed} failed", ""]
    with open(path, "w", encoding="utf-8") as f:
        f.write("\n".join(lines))


def signature(fails):
    """What failed, light numbers left out: {"light diffuse", "image", "silhouette pixels", …}."""
    return {re.sub(r"light \d+", "light", name) for name, *_ in fails}


def candidates(scene):
    """Smaller variants of the scene: one light, object or transform step fewer, or 1 sample."""
    def variant(change):
        v = json.loads(json.dumps(scene))
        change(v)
        return v
    if len(scene["lights"]) > 1:
        for i in range(len(scene["lights"])):
            yield f"without light {i} ({scene['lights'][i]['name']})", variant(lambda v: v["lights"].pop(i))
    if len(scene["objects"]) > 1:
        for i in range(len(scene["objects"])):
            yield f"without object {i} ({scene['objects'][i]['name']})", variant(lambda v: v["objects"].pop(i))
    if scene["output"]["samples"] > 1:
        yield "with 1 sample", variant(lambda v: v["output"].update(samples=1))
    for i, obj in enumerate(scene["objects"]):
        for j in range(len(obj.get("transform", []))):
            yield (f"without step {j} of object {i} ({next(iter(obj['transform'][j]))})",
                   variant(lambda v: v["objects"][i]["transform"].pop(j)))


def reduce_seed(args):
    """Removes lights, objects, transform steps and samples from a failing seed's scene while it
    still fails in one of the same comparisons; writes DIR/seedS-reduced.json and its report."""
    seed, top = args.reduce, os.path.abspath(args.dir)
    work = os.path.join(top, "reduce-work")
    os.makedirs(work, exist_ok=True)
    phong = os.path.abspath(args.phong)
    stem = f"seed{seed}-reduced"

    def run(scene):
        path = os.path.join(work, stem + ".json")
        with open(path, "w", encoding="utf-8") as f:
            f.write(dumps(scene) + "\n")
        shutil.rmtree(os.path.join(work, stem), ignore_errors=True)
        done = subprocess.run([phong, "validate", path, "--report", work, "--threads", "1"],
                              stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        status = "PASS" if re.search(rf"^PASS {stem}:", done.stdout, re.M) else "FAIL"
        return status, failing_comparisons(os.path.join(work, stem))[0]

    scene = generate(seed)
    status, fails = run(scene)
    if status == "PASS":
        print(f"seed {seed} passes: nothing to reduce")
        return 0
    target = signature(fails)
    print(f"seed {seed}: {describe_fails(fails)}", flush=True)
    steps = []
    changed = True
    while changed:
        changed = False
        for what, smaller in candidates(scene):
            status, f = run(smaller)
            if status != "PASS" and signature(f) & target:
                print(f"  {what}: still {describe_fails(f)}", flush=True)
                scene, fails, changed = smaller, f, True
                steps.append(what)
                break
    scene["description"] = (f"random_scene.py --seed {seed}, reduced ({'; '.join(steps) or 'nothing removed'}): "
                            + summary(scene))
    status, fails = run(scene)
    final = os.path.join(top, stem + ".json")
    shutil.copy(os.path.join(work, stem + ".json"), final)
    shutil.rmtree(os.path.join(top, stem), ignore_errors=True)
    shutil.move(os.path.join(work, stem), os.path.join(top, stem))
    shutil.rmtree(work, ignore_errors=True)
    print(f"reduced: {final} ({summary(scene)})\n  {status}: {describe_fails(fails)}\n  report: {os.path.join(top, stem, 'report.md')}")
    return 0


def coverage(seeds):
    """Prints each feature's first seeds and a greedy cover of ALL_FEATURES by as few seeds as
    possible, preferring seeds without HAZARDS."""
    table = {s: features(generate(s)) for s in seeds}
    safe = {s: f for s, f in table.items() if not f & set(HAZARDS)}
    for feat in ALL_FEATURES + HAZARDS:
        have = [s for s in seeds if feat in table[s]]
        print(f"{feat:20s} {len(have):5d} seeds  e.g. {' '.join(map(str, have[:8]))}")
    left, chosen = set(ALL_FEATURES), []
    while left:
        best = max(safe, key=lambda s: (len(safe[s] & left), -s), default=None)
        if best is None or not safe[best] & left:
            break
        chosen.append(best)
        left -= safe[best]
    print("greedy cover:", " ".join(map(str, chosen)), "| uncovered:", " ".join(sorted(left)) or "none")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__.split("\n\n", 1)[1])
    p.add_argument("--seed", type=int, help="the scene's seed")
    p.add_argument("--out", help="write the scene here (else JSON on stdout)")
    p.add_argument("--features", action="store_true", help="print only the seed's feature summary")
    p.add_argument("--validate", metavar="PHONG", help="after --out, run PHONG validate on the scene")
    p.add_argument("--report", default="validation-report", help="report folder for --validate")
    p.add_argument("--campaign", type=parse_seeds, metavar="SEEDS", help="seeds to generate and validate")
    p.add_argument("--dir", default="random-campaign", help="the campaign's folder")
    p.add_argument("--phong", default="build/app/phong", help="the phong executable for --campaign")
    p.add_argument("--batch", type=int, default=5, help="scenes per phong validate run")
    p.add_argument("--jobs", type=int, default=1, help="phong validate runs at once")
    p.add_argument("--keep-passing", action="store_true", help="keep the passing scenes' reports too (OUT/passed/)")
    p.add_argument("--reduce", type=int, metavar="SEED", help="shrink a failing seed's scene (into --dir)")
    p.add_argument("--without", default="", metavar="LIST",
                   help="comma-separated features to take out of every scene, for diagnosis: "
                   + "; ".join(f"{k}: {v}" for k, v in WITHOUT_CHOICES.items()))
    p.add_argument("--coverage", type=parse_seeds, metavar="SEEDS", help="feature coverage of these seeds")
    args = p.parse_args()
    WITHOUT.extend(w for w in args.without.split(",") if w)
    for w in WITHOUT:
        if w not in WITHOUT_CHOICES:
            p.error(f"--without {w}: expected one of {', '.join(WITHOUT_CHOICES)}")

    if args.campaign:
        return campaign(args)
    if args.reduce is not None:
        return reduce_seed(args)
    if args.coverage:
        coverage(args.coverage)
        return 0
    if args.seed is None:
        p.error("give --seed, --campaign or --coverage")
    if args.features:
        print(f"seed {args.seed}: {summary(generate(args.seed))}")
        return 0
    if args.out is None:
        if args.validate:
            p.error("--validate needs --out")
        sys.stdout.write(dumps(generate(args.seed)) + "\n")
        return 0
    scene = write_scene(args.seed, args.out)
    print(f"seed {args.seed}: {summary(scene)}", flush=True)
    if args.validate:
        return subprocess.call([args.validate, "validate", args.out, "--report", args.report, "--threads", "1"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
