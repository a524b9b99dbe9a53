#!/usr/bin/env python3
"""phong against POV-Ray 3.7 (and Embree 3 on the meshes), side by side, in one run.

For each benchmark scene (bench/make_scenes.py) and each of --runs repetitions, in turn:
  * phong render --threads 2 --stats  -> load / build / trace / write and whole-process wall time
  * phong render of --batch copies of the scene in one process -> wall time per image, the
    process start-up (OpenImageIO's shared libraries) shared, as in reference-image generation
  * trace_bench (3 renders in one process, no image written) -> phong's own trace: the median
    of the 2nd and 3rd, which reuse the 1st's memory as a batch does
  * povray +WT2 on the exported SDL    -> its own Parse and Trace Time, and its wall time
  * embree_bench (mesh scenes, if built) -> the same camera and shadow rays through Embree
Prints a markdown table against issue 15's targets (print_row), medians with the spread
(min–max), and writes the raw runs as JSON.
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

STATS = re.compile(r"load ([\d.]+) s, build ([\d.]+) s, trace ([\d.]+) s, write ([\d.]+) s, total ([\d.]+) s; "
                   r"waited ([\d.]+) s for OpenImageIO")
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
    trace_bench = os.path.join(build, "bench", "trace_bench")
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
                               "write": float(m[4]), "total": float(m[5]), "wait": float(m[6])})
            if args.batch > 0:
                wall, out = run([phong, "render"] + batch + ["-o", os.path.join(batch_dir, "{scene}.exr"),
                                                             "--threads", "2", "--stats"])
                r["phong"][-1]["batch_per_image"] = wall / args.batch
                # The last image's trace: the first shares the CPU with OpenImageIO loading.
                r["phong"][-1]["batch_trace"] = float(STATS.findall(out)[-1][2])
            if os.path.exists(trace_bench):  # phong's own trace: in-process, nothing else running
                _, out = run([trace_bench, scene, "--renders", "3", "--threads", "2"])
                r["phong"][-1]["own_trace"] = med(json.loads(out.strip().splitlines()[-1])["trace_s"][1:])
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


def spread(xs, fmt="{:.3f}"):
    """Median (min–max)."""
    return (fmt + " (" + fmt + "–" + fmt + ")").format(med(xs), min(xs), max(xs))


def print_row(name, r, header):
    """One row against issue 15's targets: POV-Ray trace ÷ phong trace (phong's own trace,
    trace_bench's: in a batch an image's trace shares the CPU with the last image's write, in a
    single process with OpenImageIO loading), POV-Ray
    whole process ÷ phong's per image in a batch, and one image per process beside with its
    stages and its wait for OpenImageIO; Embree's one-ray and 16-wide times on the meshes.
    Ratios are per run (phong and POV-Ray alternate): median (min–max)."""
    if header:
        print("| scene | POV-Ray trace s (wall s) | phong trace s | POV trace ÷ phong trace | phong batch s/image "
              "| POV wall ÷ phong batch | phong single process: wall s | load / build / trace / write / OIIO wait s "
              "| POV wall ÷ phong wall | Embree 1-ray / 16-wide s | phong trace ÷ Embree 1-ray |")
        print("|---|---|---|---|---|---|---|---|---|---|---|")
    ph, pv = r["phong"], r["pov"]
    cols = [name]
    est = " (×%d est.)" % r["pov_scale"] if r["pov_scale"] > 1 else ""
    cols.append(f"{med([p['trace'] for p in pv]):.3f}{est} ({med([p['wall'] for p in pv]):.2f})" if pv else "–")
    batch, own = "batch_per_image" in ph[0], "own_trace" in ph[0]
    cols.append(spread([p["own_trace"] for p in ph]) if own else "–")
    cols.append(spread([p["trace"] / q["own_trace"] for p, q in zip(pv, ph)], "{:.2f}") if pv and own else "–")
    cols.append(spread([p["batch_per_image"] for p in ph]) if batch else "–")
    cols.append(spread([p["wall"] / q["batch_per_image"] for p, q in zip(pv, ph)], "{:.2f}") if pv and batch else "–")
    cols.append(spread([p["wall"] for p in ph]))
    cols.append(" / ".join(f"{med([p[k] for p in ph]):.3f}" for k in ("load", "build", "trace", "write", "wait")))
    cols.append(spread([p["wall"] / q["wall"] for p, q in zip(pv, ph)], "{:.2f}") if pv else "–")
    if r["embree"]:
        e = r["embree"]
        cols.append(f"{med([x['single'] for x in e]):.3f} / {med([x['packet16'] for x in e]):.3f}")
        cols.append(spread([q["own_trace"] / x["single"] for q, x in zip(ph, e)], "{:.2f}") if own else "–")
    else:
        cols += ["–", "–"]
    print("| " + " | ".join(cols) + " |")


if __name__ == "__main__":
    main()
