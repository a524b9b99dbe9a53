#!/usr/bin/env python3
"""Run time against error: N×N samples (N = 1…8) against a 16×16 phong reference, for phong and
for POV-Ray (rendered at N× resolution without AA, box-filtered N×N with oiiotool), on the
same axes, one panel per scene. Writes docs/error-vs-time.png (gnuplot) and the data beside it.

  bench/sweep.py [--build build-perf] [--scenes NAME…] [--width 480 --height 270] [--max-n 8]
                 [--out docs] [--work BUILD/sweep] [--plot-only]

The scenes are those of the benchmark table (bench/run.py SCENES, the growth rows left out),
plus lights-100. Reduced resolution by default (POV-Ray at 8× of 1080p would take minutes per
point); error is measured on the RGB image clipped to [0, 1], since POV-Ray's PNG16 output clips.

Windowed lights: POV-Ray has none (the exporter splits such a scene into one pass per light), so
it renders bench/run.py's pov_fade stand-in instead (same lights, pov_fade of the same distance,
one pass), and its error is measured against phong's 16×16 image of that stand-in, not of the
scene phong's curve is measured on. For lights-1000 even that is unaffordable at 480×270 (phong,
which cannot cull pov_fade lights, takes 7–12 s per sample per pixel on the stand-in, so 30+ min
for its 16×16 reference; POV-Ray 10–15 s at N = 1, so 11–16 min at N = 8): POV-Ray is timed at
N = 1 only, drawn as a vertical line, with no error.
"""
import argparse
import json
import math
import os
import re
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
from run import POV_TIME, SCENES, STATS, pov_variant, run  # noqa: E402  (bench/run.py)

ERR = re.compile(r"RMS error = ([\d.e+-]+).*?Max error\s*=\s*([\d.e+-]+)", re.S)
DEFAULT_SCENES = [name for name, desc, _ in SCENES if not desc.startswith("growth")] + ["lights-100"]
# POV-Ray timed at N = 1 only, without an error (see above).
POV_TIME_ONLY = {"lights-1000"}


def error(ref, img):
    p = subprocess.run(["idiff", "-a", ref, img], capture_output=True, text=True)
    m = ERR.search(p.stdout)
    return (float(m[1]), float(m[2])) if m else (0.0, 0.0)


def link(target, path):
    if os.path.lexists(path) and os.readlink(path) != target:
        os.remove(path)
    if not os.path.lexists(path):
        os.symlink(target, path)
    return path


def clipped(img):
    out = img[:-len(".exr")] + "-clip.exr"
    run(["oiiotool", img, "--clamp:min=0:max=1", "-o", out])
    return out


def has_windowed(scene):
    with open(scene) as f:
        return any((l.get("attenuation") or {}).get("model") == "windowed" for l in json.load(f)["lights"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(HERE, "..", "build-perf"))
    ap.add_argument("--scenes", nargs="*", default=DEFAULT_SCENES)
    ap.add_argument("--width", type=int, default=480)
    ap.add_argument("--height", type=int, default=270)
    ap.add_argument("--max-n", type=int, default=8)
    ap.add_argument("--out", default=os.path.join(HERE, "..", "docs"))
    ap.add_argument("--work", default=None, help="intermediate images (default BUILD/sweep)")
    ap.add_argument("--plot-only", action="store_true", help="re-plot OUT/error-vs-time.dat")
    args = ap.parse_args()
    if args.plot_only:
        return plot_data(os.path.join(args.out, "error-vs-time.dat"), args.out)
    t_start = time.monotonic()
    build = os.path.abspath(args.build)
    scenes = os.path.join(build, "bench-scenes")
    if not os.path.exists(os.path.join(scenes, "mesh-1.3M.json")):
        subprocess.run([sys.executable, os.path.join(HERE, "make_scenes.py"), scenes], check=True)
    work = os.path.abspath(args.work or os.path.join(build, "sweep"))
    # A private copy of phong and of its OIIO module (loaded from beside the executable), so that
    # a rebuild of BUILD during the sweep's minutes cannot put two builds into one plot.
    bin_dir = os.path.join(work, "bin")
    os.makedirs(bin_dir, exist_ok=True)
    for f in ("phong", "libphong-oiio.so"):
        shutil.copy2(os.path.join(build, "app", f), bin_dir)
    phong = os.path.join(bin_dir, "phong")
    built = time.strftime("%Y-%m-%d %H:%M:%S", time.localtime(os.path.getmtime(phong)))
    # The scenes under a second name ("-again", for phong's timing) and the pov_fade stand-ins
    # are made here, with models/ beside them, as run.py does for its batch copies.
    links = os.path.join(work, "scenes")
    os.makedirs(links, exist_ok=True)
    os.makedirs(args.out, exist_ok=True)
    link(os.path.join(scenes, "models"), os.path.join(links, "models"))
    size = ["--width", str(args.width), "--height", str(args.height)]

    refs = []

    def reference(scene, stem):
        ref = os.path.join(work, f"{stem}-ref.exr")
        wall, _ = run([phong, "render", scene, "-o", ref, "--samples", "16", "--threads", "2"] + size)
        refs.append(f"# reference {stem}: phong 16x16, {wall:.1f} s wall\n")
        print(refs[-1].strip(), flush=True)
        return clipped(ref)

    rows = []
    for name in args.scenes:
        src = os.path.join(scenes, name + ".json")
        scene = link(src, os.path.join(links, name + ".json"))
        again = link(src, os.path.join(links, name + "-again.json"))
        ref_clip = reference(scene, name)
        pov_scene, pov_ref, pov_who, pov_max = scene, ref_clip, "povray", args.max_n
        if has_windowed(src):
            pov_scene = pov_variant(src, os.path.join(links, name + ".pov-variant.json"))
            pov_who = "povray-fade"
            if name in POV_TIME_ONLY:
                pov_ref, pov_max = None, 1
            else:
                pov_ref = reference(pov_scene, name + ".pov-variant")
        for n in range(1, args.max_n + 1):
            # The scene twice in one process; the second image's trace time is the one taken,
            # as the first shares the CPU with OpenImageIO loading (image/image_library.h).
            wall, out = run([phong, "render", scene, again, "-o", os.path.join(work, "{scene}" + f"-phong-{n}.exr"),
                             "--samples", str(n), "--threads", "2", "--stats"] + size)
            rms, mx = error(ref_clip, clipped(os.path.join(work, f"{name}-phong-{n}.exr")))
            rows.append((name, "phong", n, float(STATS.findall(out)[-1][2]), wall / 2, rms, mx))
            print(rows[-1], flush=True)
            if n > pov_max:
                continue
            pov_dir = os.path.join(work, f"pov-{name}-{n}")
            os.makedirs(pov_dir, exist_ok=True)
            run([phong, "export-pov", pov_scene, "-o", os.path.join(pov_dir, "scene.pov"), "--width",
                 str(args.width * n), "--height", str(args.height * n), "--samples", "1"])
            with open(os.path.join(pov_dir, "scene.sh")) as f:
                line = [l for l in f if l.startswith("povray")][0]
            cmd = [a.strip("'") for a in line.split() if not a.startswith("'+WT")] + ["+WT2"]
            wall, out = run(cmd, cwd=pov_dir)
            trace = dict(POV_TIME.findall(out))["Trace"]
            if pov_ref is None:
                rms = mx = math.nan
            else:
                small = os.path.join(work, f"{name}-pov-{n}.exr")
                # --cut: at some factors (7) oiiotool's box resize leaves one extra column.
                run(["oiiotool", os.path.join(pov_dir, "scene.png"), "--resize:filter=box", f"{args.width}x{args.height}",
                     "--cut", f"{args.width}x{args.height}+0+0", "-d", "float", "-o", small])
                rms, mx = error(pov_ref, small)
            rows.append((name, pov_who, n, float(trace), wall, rms, mx))
            print(rows[-1], flush=True)
    data = os.path.join(args.out, "error-vs-time.dat")
    with open(data, "w") as f:
        f.write("# scene renderer N trace_s wall_s rms max\n")
        f.write(f"# phong built {built}\n")
        f.write(f"# size {args.width}x{args.height}, reference 16x16; povray-fade: POV-Ray on the pov_fade stand-in "
                "(bench/run.py pov_variant) against phong's 16x16 image of it, nan: timed only\n")
        f.writelines(refs)
        for r in rows:
            f.write(" ".join(str(x) for x in r) + "\n")
    plot_data(data, args.out)
    print(f"sweep took {time.monotonic() - t_start:.0f} s")


def plot_data(data, out):
    """One panel per scene: phong blue, POV-Ray red (povray*: on the pov_fade stand-in; timed only:
    a dotted vertical line); RMS solid, max dashed."""
    rows, size = [], "?"
    with open(data) as f:
        for line in f:
            if line.startswith("# size "):
                size = line.split()[2].rstrip(",")
            elif not line.startswith("#") and line.strip():
                s, who, n, trace, wall, rms, mx = line.split()
                rows.append((s, who, int(n), float(trace), float(rms)))
    descs = {name: desc.replace("growth: ", "") for name, desc, _ in SCENES}
    names = list(dict.fromkeys(r[0] for r in rows))
    panels = []
    for name in names:
        mine = [r for r in rows if r[0] == name]
        timed = [r for r in mine if math.isnan(r[4])]
        plot, pre, note = [], "", "\\n \\n "
        for who, colour, pt in (("phong", "#1f5fbf", 7), ("povray", "#c0392b", 5), ("povray-fade", "#c0392b", 5)):
            if not any(r[1] == who and not math.isnan(r[4]) for r in mine):
                continue
            label = "povray*" if who == "povray-fade" else who
            sel = f"< grep '^{name} {who} ' {data}"
            plot.append(f'"{sel}" using 4:6 with linespoints lc rgb "{colour}" pt {pt} title "{label} RMS"')
            plot.append(f'"{sel}" using 4:7 with linespoints lc rgb "{colour}" dt 2 pt {pt} title "{label} max"')
            if who == "povray-fade":
                pre = ('set label 2 "povray* levels off:\\nits PNG clips each sample\\nbefore the box filter" '
                       'at graph 0.97, graph 0.9 right tc rgb "#c0392b"\n')
                note = ("\\npovray*: POV-Ray on the pov_fade stand-in (no windowed"
                        "\\nlights in POV-Ray), error vs phong's 16x16 of it")
        if timed:
            t = timed[0][3]
            times = [r[3] for r in mine]
            pre = (f"set xrange [{min(times) / 1.5}:{max(times) * 2}]\n"
                   f'set arrow 1 from first {t}, graph 0 to first {t}, graph 1 nohead lc rgb "#c0392b" dt 3 lw 2\n'
                   f'set label 1 "POV-Ray, pov_fade\\nstand-in, N = {timed[0][2]}:\\n{t:.1f} s (timed only)" '
                   f'at first {t}, graph 0.35 right offset -0.5,0 tc rgb "#c0392b"\n')
            note = ("\\nno POV-Ray curve: no windowed lights in POV-Ray,"
                    "\\nits pov_fade stand-in too slow beyond N = 1")
        panels.append(f'{pre}set title "{name}\\n{descs.get(name, "")}{note}"\n'
                      f'plot {", ".join(plot)}\nunset arrow\nunset label\nset autoscale x')
    rows_n = math.ceil(len(names) / 4)
    cols = math.ceil(len(names) / rows_n)
    gp = f"""set terminal pngcairo noenhanced size {500 * cols},{500 * rows_n}
set output '{os.path.join(out, "error-vs-time.png")}'
set multiplot layout {rows_n},{cols}
set logscale xy
set xlabel 'trace time, s (2 threads, {size})'
set ylabel 'error vs 16x16 phong reference'
set lmargin 12
set rmargin 3
set key outside below horizontal maxrows 2 samplen 3
set grid
{chr(10).join(panels)}
unset multiplot
"""
    subprocess.run(["gnuplot"], input=gp, text=True, check=True)


if __name__ == "__main__":
    main()
