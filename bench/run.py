#!/usr/bin/env python3
"""phong against POV-Ray 3.7 (and Embree 3 on the meshes), side by side, in one run.

For each benchmark scene (bench/make_scenes.py) and each of --runs repetitions, in turn:
  * phong render --threads 2 --stats  -> load / build / trace / write and whole-process wall time
  * phong render of --batch copies of the scene in one process -> wall time per image, the
    process start-up (OpenImageIO's shared libraries) shared, as in reference-image generation
  * povray +WT2 on the exported SDL    -> its own Parse and Trace Time, and its wall time
  * embree_bench (mesh scenes, if built) -> the same camera and shadow rays through Embree
Prints a markdown table of medians with the spread (min-max) of the per-run ratio
POV-Ray trace time / phong whole-process time, and writes the raw runs as JSON.
Benchmarks only: nothing here is a test, and no figure is gated.
"""
import argparse
import json
import os
import re
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))

# name, description, POV-Ray scale (1 = same size; k = rendered at 1/k of the pixels and
# scaled by k, for scenes POV-Ray would take minutes over)
SCENES = [
    ("sphere-plane", "1 sphere + plane, 1 light", 1),
    ("spheres100", "100 spheres + plane, 4 lights, shadows", 1),
    ("spheres100-noshadow", "100 spheres + plane, 4 lights, no shadows", 1),
    ("field-87", "87 objects of 4 kinds + plane, 3 lights, shadows", 1),
    ("mesh-327k", "327 680-triangle mesh + plane, 1 light, shadows", 1),
    ("mesh-1.3M", "1.31 M-triangle mesh + plane, 1 light, shadows", 1),
    ("lights-1000", "1000 windowed lights (r0 = 1.5) over 400 spheres", 16),
    ("growth-spheres-1", "growth: 1 sphere + plane", 1),
    ("growth-spheres-100", "growth: 100 spheres + plane", 1),
    ("growth-spheres-10000", "growth: 10 000 spheres + plane", 1),
    ("lights-1", "growth: 1 windowed light", 1),
    ("lights-10", "growth: 10 windowed lights", 1),
    ("lights-100", "growth: 100 windowed lights", 4),
]

STATS = re.compile(r"load ([\d.]+) s, build ([\d.]+) s, trace ([\d.]+) s, write ([\d.]+) s, total ([\d.]+) s")
POV_TIME = re.compile(r"(Parse|Trace) Time:.*\(([\d.]+) seconds\)")


def run(cmd, cwd=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    wall = time.monotonic() - t0
    if p.returncode != 0:
        sys.exit(f"failed ({p.returncode}): {' '.join(cmd)}\n{p.stderr[-2000:]}")
    return wall, p.stdout + p.stderr


def pov_variant(scene_path, out_path):
    """POV-Ray has no windowed attenuation (the exporter then splits into one pass per light):
    benchmark it on the same scene with pov_fade lights of the same distance, one pass, which
    costs POV-Ray the same per light and is what it can express."""
    with open(scene_path) as f:
        s = json.load(f)
    for l in s["lights"]:
        a = l.get("attenuation")
        if a and a["model"] == "windowed":
            l["attenuation"] = {"model": "pov_fade", "distance": a["radius"], "power": 2}
    with open(out_path, "w") as f:
        json.dump(s, f)
    return out_path


def med(xs):
    return statistics.median(xs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build-perf"))
    ap.add_argument("--scenes", default=None, help="scene folder (default BUILD/bench-scenes)")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--only", nargs="*", help="scene names to run")
    ap.add_argument("--no-pov", action="store_true")
    ap.add_argument("--json", default=None, help="write raw runs here")
    ap.add_argument("--batch", type=int, default=5, help="images per process for the batch column (0: skip)")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    phong = os.path.join(build, "app", "phong")
    embree = os.path.join(build, "bench", "embree_bench")
    scenes = os.path.abspath(args.scenes or os.path.join(build, "bench-scenes"))
    work = os.path.join(build, "bench-out")
    os.makedirs(work, exist_ok=True)
    if not os.path.exists(os.path.join(scenes, "mesh-1.3M.json")):
        subprocess.run([sys.executable, os.path.join(HERE, "make_scenes.py"), scenes], check=True)

    results = {}
    for name, desc, pov_scale in SCENES:
        if args.only and name not in args.only:
            continue
        scene = os.path.join(scenes, name + ".json")
        r = {"desc": desc, "phong": [], "pov": [], "embree": [], "pov_scale": pov_scale}
        pov_dir = os.path.join(work, "pov-" + name)
        if not args.no_pov:
            os.makedirs(pov_dir, exist_ok=True)
            src = pov_variant(scene, os.path.join(scenes, name + ".pov-variant.json"))
            extra = []
            if pov_scale > 1:
                k = int(round(pov_scale ** 0.5))
                extra = ["--width", str(1920 // k), "--height", str(1080 // k)]
            run([phong, "export-pov", src, "-o", os.path.join(pov_dir, "scene.pov")] + extra)
            with open(os.path.join(pov_dir, "scene.sh")) as f:
                line = [l for l in f if l.startswith("povray")][0]
            pov_cmd = [a.strip("'") for a in line.split()]
            pov_cmd = [a for a in pov_cmd if not a.startswith("+WT")] + ["+WT2"]
        batch_dir = os.path.join(work, "batch-" + name)
        if args.batch > 0:
            os.makedirs(batch_dir, exist_ok=True)
            for i in range(args.batch):  # the same scene under other names; models/ beside them
                link = os.path.join(batch_dir, f"{name}-{i}.json")
                if not os.path.lexists(link):
                    os.symlink(scene, link)
            if os.path.isdir(os.path.join(scenes, "models")) and not os.path.lexists(os.path.join(batch_dir, "models")):
                os.symlink(os.path.join(scenes, "models"), os.path.join(batch_dir, "models"))
            batch = [os.path.join(batch_dir, f"{name}-{i}.json") for i in range(args.batch)]
        for k in range(args.runs):
            wall, out = run([phong, "render", scene, "-o", os.path.join(work, name + ".exr"), "--threads", "2", "--stats"])
            m = STATS.search(out)
            r["phong"].append({"wall": wall, "load": float(m[1]), "build": float(m[2]), "trace": float(m[3]),
                               "write": float(m[4]), "total": float(m[5])})
            if args.batch > 0:
                wall, out = run([phong, "render"] + batch + ["-o", os.path.join(batch_dir, "{scene}.exr"),
                                                             "--threads", "2", "--stats"])
                r["phong"][-1]["batch_per_image"] = wall / args.batch
                # The last image's trace: the first shares the CPU with OpenImageIO loading.
                r["phong"][-1]["batch_trace"] = float(STATS.findall(out)[-1][2])
            if not args.no_pov:
                wall, out = run(pov_cmd, cwd=pov_dir)
                t = dict((a, float(b)) for a, b in POV_TIME.findall(out))
                r["pov"].append({"wall": wall * pov_scale, "parse": t.get("Parse", 0),
                                 "trace": t.get("Trace", 0) * pov_scale})
            if name.startswith("mesh") and os.path.exists(embree):
                _, out = run([embree, scene, "--threads", "2"])
                r["embree"].append(json.loads(out.strip().splitlines()[-1]))
        results[name] = r
        print_row(name, r, header=len(results) == 1)
        sys.stdout.flush()
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=1)


def print_row(name, r, header):
    if header:
        print("| scene | POV-Ray trace s (wall s) | phong total s (wall s) | load / build / trace / write s "
              "| POV trace ÷ phong wall | POV trace ÷ phong total | phong batch wall s/image | POV trace ÷ phong batch "
              "| phong trace in batch s | Embree 1-ray / 16-wide s |")
        print("|---|---|---|---|---|---|---|---|---|---|")
    ph = r["phong"]
    cols = [f"{name}"]
    if r["pov"]:
        pv = r["pov"]
        est = " (×%d est.)" % r["pov_scale"] if r["pov_scale"] > 1 else ""
        cols.append(f"{med([p['trace'] for p in pv]):.3f}{est} ({med([p['wall'] for p in pv]):.2f})")
    else:
        cols.append("–")
    cols.append(f"{med([p['total'] for p in ph]):.3f} ({med([p['wall'] for p in ph]):.3f})")
    cols.append(" / ".join(f"{med([p[k] for p in ph]):.3f}" for k in ("load", "build", "trace", "write")))
    if r["pov"]:
        for key in ("wall", "total"):
            ratios = [p["trace"] / q[key] for p, q in zip(r["pov"], ph)]
            cols.append(f"{med(ratios):.2f} ({min(ratios):.2f}–{max(ratios):.2f})")
    else:
        cols += ["–", "–"]
    if "batch_per_image" in ph[0]:
        cols.append(f"{med([p['batch_per_image'] for p in ph]):.3f}")
        if r["pov"]:
            ratios = [p["trace"] / q["batch_per_image"] for p, q in zip(r["pov"], ph)]
            cols.append(f"{med(ratios):.2f} ({min(ratios):.2f}–{max(ratios):.2f})")
        else:
            cols.append("–")
    else:
        cols += ["–", "–"]
    cols.append(f"{med([p['batch_trace'] for p in ph]):.3f}" if "batch_trace" in ph[0] else "–")
    if r["embree"]:
        e = r["embree"]
        cols.append(f"{med([x['single'] for x in e]):.3f} / {med([x['packet16'] for x in e]):.3f}")
    else:
        cols.append("–")
    print("| " + " | ".join(cols) + " |")


if __name__ == "__main__":
    main()
