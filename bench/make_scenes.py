#!/usr/bin/env python3
"""Generates the benchmark scenes (JSON, plus OBJ meshes) into a folder.

Deterministic (fixed seeds), 1920x1080 at 1 sample unless overridden on the command line.
Meshes are subdivided icospheres with smooth (unit, radial) vertex normals: 20*4^k triangles,
k = 7 -> 327 680, k = 8 -> 1 310 720. Not a test: bench/run.sh renders these with phong and
POV-Ray side by side.
"""
import json
import math
import os
import random
import sys

W, H = 1920, 1080


def base(desc, camera, lights, objects, materials, ambient=(0.3, 0.3, 0.3)):
    return {
        "format": "phong-scene", "version": 1, "description": desc,
        "output": {"width": W, "height": H, "samples": 1},
        "camera": camera, "ambient": list(ambient), "background": [0.02, 0.03, 0.05],
        "materials": materials, "lights": lights, "objects": objects,
    }


MATS = {
    "red": {"color": [0.9, 0.25, 0.2], "ka": 0.1, "kd": 0.7, "ks": 0.5, "n": 40},
    "blue": {"color": [0.2, 0.3, 0.85], "ka": 0.12, "kd": 0.6, "ks": 0.3, "n": 12},
    "gold": {"color": [0.9, 0.7, 0.3], "ka": 0.1, "kd": 0.5, "ks": 0.8, "n": 150},
    "floor": {"color": [0.7, 0.7, 0.65], "ka": 0.15, "kd": 0.7, "ks": 0.0, "n": 5},
}
FLOOR = {"type": "plane", "point": [0, -1, 0], "normal": [0, 1, 0], "material": "floor"}
CAM = {"type": "perspective", "position": [0, 2.5, 9], "look_at": [0, 0, 0], "up": [0, 1, 0], "fov": 40}


def point_light(p, i, shadows=True, att=None):
    l = {"type": "point", "position": list(p), "intensity": list(i), "shadows": shadows}
    if att:
        l["attenuation"] = att
    return l


def sphere_field(n, seed=1, extent=None):
    """n spheres on a jittered grid over the floor, radius shrinking with density."""
    rng = random.Random(seed)
    side = max(1, math.ceil(math.sqrt(n)))
    extent = extent or (8.0 if n > 1 else 0.0)
    cell = (2 * extent / side) if side > 1 else 2.0
    r = min(1.0, 0.35 * cell) if n > 1 else 1.0
    objs = []
    names = ["red", "blue", "gold"]
    for k in range(n):
        i, j = k % side, k // side
        x = -extent + (i + 0.5) * cell + rng.uniform(-0.1, 0.1) * cell if n > 1 else 0.0
        z = -extent + (j + 0.5) * cell + rng.uniform(-0.1, 0.1) * cell if n > 1 else 0.0
        objs.append({"type": "sphere", "center": [round(x, 6), round(-1 + r, 6), round(z, 6)],
                     "radius": round(r, 6), "material": names[k % 3]})
    return objs


def object_field(n, seed=3, extent=7.0):
    """n objects of four kinds (spheres, boxes, cylinders, cones, in turn) on a jittered grid
    over the floor, each standing on it."""
    rng = random.Random(seed)
    side = math.ceil(math.sqrt(n))
    cell = 2 * extent / side
    r = 0.3 * cell
    names = ["red", "blue", "gold"]
    objs = []
    for k in range(n):
        i, j = k % side, k // side
        x = round(-extent + (i + 0.5) * cell + rng.uniform(-0.1, 0.1) * cell, 6)
        z = round(-extent + (j + 0.5) * cell + rng.uniform(-0.1, 0.1) * cell, 6)
        h = round(rng.uniform(0.6, 1.6) * r * 2, 6)
        m = names[k % 3]
        kind = k % 4
        if kind == 0:
            objs.append({"type": "sphere", "center": [x, round(-1 + r, 6), z], "radius": round(r, 6), "material": m})
        elif kind == 1:
            objs.append({"type": "box", "min": [round(x - r, 6), -1, round(z - r, 6)],
                         "max": [round(x + r, 6), round(-1 + h, 6), round(z + r, 6)], "material": m})
        elif kind == 2:
            objs.append({"type": "cylinder", "base": [x, -1, z], "cap": [x, round(-1 + h, 6), z],
                         "radius": round(0.8 * r, 6), "material": m})
        else:
            objs.append({"type": "cone", "base": [x, -1, z], "base_radius": round(r, 6),
                         "cap": [x, round(-1 + h, 6), z], "cap_radius": 0, "material": m})
    return objs


def icosphere(levels):
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    v = [tuple(c / math.sqrt(sum(x * x for x in p)) for c in p) for p in v]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2),
         (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5),
         (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    for _ in range(levels):
        cache = {}
        def mid(a, b):
            key = (a, b) if a < b else (b, a)
            if key not in cache:
                p = [(v[a][i] + v[b][i]) / 2 for i in range(3)]
                n = math.sqrt(sum(x * x for x in p))
                v.append(tuple(x / n for x in p))
                cache[key] = len(v) - 1
            return cache[key]
        nf = []
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            nf += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = nf
    return v, f


def write_obj(path, levels):
    v, f = icosphere(levels)
    with open(path, "w") as out:
        out.write(f"# icosphere, {len(f)} triangles, smooth radial normals\n")
        out.write("".join(f"v {x:.7f} {y:.7f} {z:.7f}\n" for x, y, z in v))
        out.write("".join(f"vn {x:.7f} {y:.7f} {z:.7f}\n" for x, y, z in v))
        out.write("".join(f"f {a+1}//{a+1} {b+1}//{b+1} {c+1}//{c+1}\n" for a, b, c in f))
    return len(f)


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "bench-scenes"
    os.makedirs(out, exist_ok=True)
    scenes = {}
    key = point_light((4, 6, 5), (0.9, 0.9, 0.9))
    scenes["sphere-plane"] = base("1 sphere + plane, 1 light with shadows", CAM, [key],
                                  [FLOOR, {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "red"}], MATS)
    four = [point_light((4, 6, 5), (0.5, 0.5, 0.5)), point_light((-5, 4, 3), (0.3, 0.25, 0.2)),
            point_light((0, 5, -6), (0.2, 0.3, 0.4)), point_light((-2, 8, 8), (0.2, 0.2, 0.2))]
    cam_field = {"type": "perspective", "position": [0, 7, 14], "look_at": [0, -1, 0], "up": [0, 1, 0], "fov": 50}
    for shadows in (True, False):
        ls = [dict(l, shadows=shadows) for l in four]
        name = "spheres100" + ("" if shadows else "-noshadow")
        scenes[name] = base(f"100 spheres + plane, 4 lights, shadows {'on' if shadows else 'off'}", cam_field, ls,
                            [FLOOR] + sphere_field(100), MATS)
    for n in (1, 100, 10000):
        scenes[f"growth-spheres-{n}"] = base(f"{n} spheres + plane, 1 light", cam_field, [key],
                                             [FLOOR] + sphere_field(n), MATS)
    # The field: 87 objects of four kinds under 3 shadowing lights, over the floor.
    three = [point_light((5, 7, 6), (0.55, 0.5, 0.45)), point_light((-6, 5, 2), (0.3, 0.3, 0.35)),
             point_light((1, 9, -7), (0.25, 0.3, 0.3))]
    scenes["field-87"] = base("87 objects (spheres, boxes, cylinders, cones) + plane, 3 lights, shadows", cam_field,
                              three, [FLOOR] + object_field(87), MATS)
    # Windowed lights of small radius over a field of spheres, scattered just above the floor.
    rng = random.Random(7)
    for nl in (1, 10, 100, 1000):
        lights = []
        for k in range(nl):
            p = (rng.uniform(-8, 8), rng.uniform(-0.2, 1.5), rng.uniform(-8, 8))
            c = (rng.uniform(0.2, 1), rng.uniform(0.2, 1), rng.uniform(0.2, 1))
            lights.append(point_light([round(x, 5) for x in p], [round(x, 4) for x in c], True,
                                      {"model": "windowed", "radius": 1.5, "exponent": 2}))
        scenes[f"lights-{nl}"] = base(f"{nl} windowed lights (radius 1.5) over 400 spheres", cam_field, lights,
                                      [FLOOR] + sphere_field(400), MATS, ambient=(0.1, 0.1, 0.1))
    os.makedirs(os.path.join(out, "models"), exist_ok=True)
    cam_mesh = {"type": "perspective", "position": [0, 1.2, 4.2], "look_at": [0, -0.1, 0], "up": [0, 1, 0], "fov": 40}
    for levels, name in ((7, "mesh-327k"), (8, "mesh-1.3M")):
        obj = os.path.join(out, "models", f"icosphere{levels}.obj")
        if not os.path.exists(obj):
            write_obj(obj, levels)
        scenes[name] = base(f"icosphere mesh ({20 * 4 ** levels} triangles) + plane, 1 light, shadows", cam_mesh, [key],
                            [FLOOR, {"type": "mesh", "file": f"models/icosphere{levels}.obj", "material": "red"}], MATS)
    for name, s in scenes.items():
        with open(os.path.join(out, name + ".json"), "w") as f:
            json.dump(s, f, indent=1)
    print(" ".join(sorted(scenes)))


if __name__ == "__main__":
    main()
