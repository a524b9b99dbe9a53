#!/usr/bin/env python3
"""Run time against error: N×N samples (N = 1…8) against a 16×16 phong reference, for phong and
for POV-Ray (rendered at N× resolution without AA, box-filtered N×N with oiiotool), on the
same axes. Writes docs/error-vs-time.png (gnuplot) and the data beside it.

  bench/sweep.py [--build build-perf] [--scenes sphere-plane spheres100 mesh-327k] [--width 480 --height 270]

Reduced resolution by default (POV-Ray at 8× of 1080p would take minutes per point); error is
measured on the RGB image clipped to [0, 1], since POV-Ray's PNG16 output clips.
"""
import argparse
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ERR = re.compile(r"RMS error = ([\d.e+-]+).*?Max error\s*=\s*([\d.e+-]+)", re.S)
STATS = re.compile(r"trace ([\d.]+) s")
POV_TRACE = re.compile(r"Trace Time:.*\(([\d.]+) seconds\)")


def run(cmd, cwd=None):
    t0 = time.monotonic()
    p = subprocess.run(cmd, cwd=cwd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"failed: {' '.join(cmd)}\n{p.stderr[-1500:]}")
    return time.monotonic() - t0, p.stdout + p.stderr


def error(ref, img):
    p = subprocess.run(["idiff", "-a", ref, img], capture_output=True, text=True)
    m = ERR.search(p.stdout)
    return (float(m[1]), float(m[2])) if m else (0.0, 0.0)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build-perf"))
    ap.add_argument("--scenes", nargs="*", default=["sphere-plane", "spheres100", "mesh-327k"])
    ap.add_argument("--width", type=int, default=480)
    ap.add_argument("--height", type=int, default=270)
    ap.add_argument("--max-n", type=int, default=8)
    ap.add_argument("--out", default=os.path.join(HERE, "..", "docs"))
    ap.add_argument("--plot-only", action="store_true", help="re-plot OUT/error-vs-time.dat")
    args = ap.parse_args()
    if args.plot_only:
        return plot_data(args, os.path.join(args.out, "error-vs-time.dat"))
    build = os.path.abspath(args.build)
    phong = os.path.join(build, "app", "phong")
    scenes = os.path.join(build, "bench-scenes")
    work = os.path.join(build, "sweep")
    os.makedirs(work, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)
    size = ["--width", str(args.width), "--height", str(args.height)]
    rows = []
    for name in args.scenes:
        scene = os.path.join(scenes, name + ".json")
        again = os.path.join(scenes, f"{name}-again.json")
        if not os.path.lexists(again):
            os.symlink(scene, again)
        ref = os.path.join(work, f"{name}-ref.exr")
        run([phong, "render", scene, "-o", ref, "--samples", "16", "--threads", "2"] + size)
        ref_clip = os.path.join(work, f"{name}-ref-clip.exr")
        run(["oiiotool", ref, "--clamp:min=0:max=1", "-o", ref_clip])
        for n in range(1, args.max_n + 1):
            img = os.path.join(work, f"{name}-phong-{n}.exr")
            # The scene twice in one process; the second image's trace time is the one taken,
            # as the first shares the CPU with OpenImageIO loading (image/image_library.h).
            wall, out = run([phong, "render", scene, again, "-o", os.path.join(work, "{scene}" + f"-phong-{n}.exr"),
                             "--samples", str(n), "--threads", "2", "--stats"] + size)
            clip = os.path.join(work, f"{name}-phong-{n}-clip.exr")
            run(["oiiotool", img, "--clamp:min=0:max=1", "-o", clip])
            rms, mx = error(ref_clip, clip)
            rows.append((name, "phong", n, float(STATS.findall(out)[-1]), wall / 2, rms, mx))
            pov_dir = os.path.join(work, f"pov-{name}-{n}")
            os.makedirs(pov_dir, exist_ok=True)
            run([phong, "export-pov", scene, "-o", os.path.join(pov_dir, "scene.pov"), "--width",
                 str(args.width * n), "--height", str(args.height * n), "--samples", "1"])
            with open(os.path.join(pov_dir, "scene.sh")) as f:
                line = [l for l in f if l.startswith("povray")][0]
            cmd = [a.strip("'") for a in line.split() if not a.startswith("'+WT")] + ["+WT2"]
            wall, out = run(cmd, cwd=pov_dir)
            png = os.path.join(pov_dir, "scene.png")
            small = os.path.join(work, f"{name}-pov-{n}.exr")
            # --cut: at some factors (7) oiiotool's box resize leaves one extra column.
            run(["oiiotool", png, "--resize:filter=box", f"{args.width}x{args.height}", "--cut",
                 f"{args.width}x{args.height}+0+0", "-d", "float", "-o", small])
            rms, mx = error(ref_clip, small)
            rows.append((name, "povray", n, float(POV_TRACE.search(out)[1]), wall, rms, mx))
            print(rows[-2], rows[-1], flush=True)
    data = os.path.join(args.out, "error-vs-time.dat")
    with open(data, "w") as f:
        f.write("# scene renderer N trace_s wall_s rms max\n")
        for r in rows:
            f.write(" ".join(str(x) for x in r) + "\n")
    plot_data(args, data)


def plot_data(args, data):
    """One panel per scene: phong blue, POV-Ray red; RMS solid, max dashed."""
    panels = []
    for name in args.scenes:
        plot = []
        for who, colour, pt in (("phong", "#1f5fbf", 7), ("povray", "#c0392b", 5)):
            sel = f"< grep '^{name} {who} ' {data}"
            plot.append(f'"{sel}" using 4:6 with linespoints lc rgb "{colour}" pt {pt} title "{who} RMS"')
            plot.append(f'"{sel}" using 4:7 with linespoints lc rgb "{colour}" dt 2 pt {pt} title "{who} max"')
        panels.append(f"set title '{name}'\nplot {', '.join(plot)}")
    gp = f"""set terminal pngcairo size {420 * len(args.scenes)},480
set output '{os.path.join(args.out, "error-vs-time.png")}'
set multiplot layout 1,{len(args.scenes)}
set logscale xy
set xlabel 'trace time, s (2 threads, {args.width}x{args.height})'
set ylabel 'error vs 16x16 phong reference'
set key bottom left
set grid
{chr(10).join(panels)}
unset multiplot
"""
    subprocess.run(["gnuplot"], input=gp, text=True, check=True)


if __name__ == "__main__":
    main()
