"""Shared by the python/ tests: the source tree, a one-sphere scene, and the Phong equation
evaluated independently of phong (numpy, float64) for that scene, per pixel centre."""

import os

import numpy as np

SOURCE_DIR = os.environ.get("PHONG_SOURCE_DIR", os.path.join(os.path.dirname(__file__), "..", ".."))
SCENES = os.path.join(SOURCE_DIR, "scenes")


def sphere_scene(width=64, height=48, samples=1, light=(3.0, 4.0, 5.0)):
    """A unit sphere at the origin under one point light, seen from +z."""
    return {
        "format": "phong-scene", "version": 1,
        "output": {"width": width, "height": height, "samples": samples},
        "camera": {"type": "perspective", "position": [0, 0.5, 4], "look_at": [0, 0, 0], "up": [0, 1, 0],
                   "fov": 40},
        "ambient": [0.2, 0.3, 0.4],
        "background": [0.05, 0.06, 0.07],
        "materials": {"m": {"color": [0.9, 0.5, 0.3], "ka": 0.3, "kd": 0.6, "ks": 0.4, "n": 20}},
        "lights": [{"type": "point", "position": list(light), "intensity": [1.0, 0.9, 0.8]}],
        "objects": [{"type": "sphere", "name": "ball", "center": [0, 0, 0], "radius": 1, "material": "m"}],
    }


def normalize(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def camera_rays(scene):
    """Unit directions of the rays through the pixel centres, H×W×3 (scene/camera.h: x0 =
    px/W − 0.5, y0 = 0.5 − py/H, direction = normalize(D + x0·R + y0·U), |D| = 1/(2·tan(fov/2)),
    |R| = W/H, |U| = 1)."""
    cam, out = scene["camera"], scene["output"]
    w, h = out["width"], out["height"]
    eye, look, up = (np.array(cam[k], float) for k in ("position", "look_at", "up"))
    forward = normalize(look - eye)
    right = normalize(np.cross(forward, up))
    true_up = np.cross(right, forward)
    D = forward * (0.5 / np.tan(np.radians(cam["fov"]) / 2))
    R = right * (w / h)
    x0 = (np.arange(w) + 0.5) / w - 0.5
    y0 = 0.5 - (np.arange(h) + 0.5) / h
    dirs = D + x0[None, :, None] * R + y0[:, None, None] * true_up
    return eye, normalize(dirs)


def phong_sphere(scene):
    """The model's I = Ia·Ka·O + Ip·(Kd·O·max(N·L, 0) + Ks·max(V·R, 0)^n) (specular only where
    N·L > 0) at the pixel centres of sphere_scene, and the mask of pixels whose ray hits the
    sphere. The sphere is convex and alone: a point it lights sees the light (S = 1)."""
    eye, d = camera_rays(scene)
    sphere = scene["objects"][0]
    c, r = np.array(sphere["center"], float), sphere["radius"]
    m = scene["materials"]["m"]
    O, ka, kd, ks, n = np.array(m["color"]), m["ka"], m["kd"], m["ks"], m["n"]
    light = scene["lights"][0]
    Lp, Ip = np.array(light["position"], float), np.array(light["intensity"], float)
    Ia = np.array(scene["ambient"], float)
    # |eye + t·d − c| = r: t² + 2t·(d·oc) + |oc|² − r² = 0, nearest root.
    oc = eye - c
    b = np.einsum("ijk,k->ij", d, oc)
    disc = b * b - (oc @ oc - r * r)
    hit = disc > 0
    t = -b - np.sqrt(np.where(hit, disc, 0))
    P = eye + t[..., None] * d
    N = (P - c) / r
    N = np.where((np.einsum("ijk,ijk->ij", N, d) > 0)[..., None], -N, N)
    V = -d
    L = normalize(Lp - P)
    NL = np.einsum("ijk,ijk->ij", N, L)
    Rv = 2 * NL[..., None] * N - L
    VR = np.clip(np.einsum("ijk,ijk->ij", V, Rv), 0, 1)
    lit = (NL > 0)[..., None]
    ambient = np.broadcast_to(Ia * ka * O, P.shape)
    diffuse = np.where(lit, Ip * kd * O * np.clip(NL, 0, 1)[..., None], 0)
    specular = np.where(lit, Ip * ks * (VR ** n)[..., None], 0)
    return hit, ambient, diffuse, specular
