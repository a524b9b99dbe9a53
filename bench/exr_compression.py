#!/usr/bin/env python3
"""The cost of each OpenEXR compression phong offers (`phong render --compression C`), side by
side in one run: write time (phong's own `--stats --json` write_s, i.e. the image handed to
OpenImageIO, compressed and written, excluding the trace) and file size, for a 1920x1080
render of the showcase scene with every layer (--layers: 17 float channels) and for the colour
image alone, float (32-bit) and half (--bits 16).

  bench/exr_compression.py [--phong build/app/phong] [--runs 3] [--scene scenes/showcase.json]
                           [--out DIR] [--json RAW.json]

Compressions alternate within each run (run 1: none, rle, …; run 2: none, rle, …), so a
change in machine load affects them alike; the table gives the median write time with its
min-max, the file size (identical every run: phong's files are reproducible, and the script
stops if one is not), and marks a compression lossy where the pixels read back (idiff) differ
from the uncompressed file's: pxr24 keeps 24 of float's 32 bits (lossless on half), b44 and
b44a compress half channels only (float ones are stored as they are), dwaa and dwab are lossy.
Prints a markdown table. Benchmarks only: nothing here is a test, and no figure is gated.
"""
import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
COMPRESSIONS = ["none", "rle", "zips", "zip", "piz", "pxr24", "b44", "b44a", "dwaa", "dwab"]
CONFIGS = [  # name, extra arguments
    ("layers, float", ["--layers"]),
    ("colour, float", []),
    ("colour, half", ["--bits", "16"]),
]


def render(phong, scene, out, compression, extra):
    cmd = [phong, "render", scene, "-o", out, "--size", "1920x1080", "--threads", "2",
           "--compression", compression, "--stats", "--json"] + extra
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"{' '.join(cmd)}: exit {p.returncode}: {p.stderr}")
    stats = json.loads(p.stderr.strip().splitlines()[-1])
    return stats["write_s"], os.path.getsize(out)


def identical(a, b):
    # idiff -fail 0 -warn 0: every channel of every pixel equal.
    return subprocess.run(["idiff", "-fail", "0", "-warn", "0", a, b], capture_output=True).returncode == 0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--phong", default=os.path.join(ROOT, "build", "app", "phong"))
    ap.add_argument("--scene", default=os.path.join(ROOT, "scenes", "showcase.json"))
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--out", default=None, help="folder for the images (default: a temporary one, removed)")
    ap.add_argument("--json", default=None, help="also write the raw runs to this file")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        out_dir = args.out or tmp
        os.makedirs(out_dir, exist_ok=True)
        times = {(cfg, c): [] for cfg, _ in CONFIGS for c in COMPRESSIONS}
        sizes = {}
        for run in range(args.runs):
            for cfg, extra in CONFIGS:
                for c in COMPRESSIONS:
                    path = os.path.join(out_dir, f"{cfg.replace(', ', '-')}-{c}.exr")
                    t, size = render(args.phong, args.scene, path, c, extra)
                    times[(cfg, c)].append(t)
                    if (cfg, c) in sizes and sizes[(cfg, c)] != size:
                        sys.exit(f"{path}: {size} bytes, {sizes[(cfg, c)]} in an earlier run: not reproducible")
                    sizes[(cfg, c)] = size
            print(f"run {run + 1}/{args.runs} done", file=sys.stderr)

        print(f"1920x1080, {os.path.relpath(args.scene, ROOT)}, {args.runs} runs; each cell: write time in s, median "
              f"(min-max); file size in MB (10^6 bytes) and against uncompressed; lossy where the pixels read back "
              f"differ from the uncompressed file's")
        print()
        print("| compression |" + "".join(f" {cfg}: write s | {cfg}: MB |" for cfg, _ in CONFIGS))
        print("|---|" + "---:|---:|" * len(CONFIGS))
        raw = []
        for c in COMPRESSIONS:
            row = f"| {c} |"
            for cfg, _ in CONFIGS:
                name = cfg.replace(", ", "-")
                lossless = identical(os.path.join(out_dir, f"{name}-none.exr"), os.path.join(out_dir, f"{name}-{c}.exr"))
                t = times[(cfg, c)]
                size = sizes[(cfg, c)]
                ratio = size / sizes[(cfg, "none")]
                row += (f" {statistics.median(t):.3f} ({min(t):.3f}–{max(t):.3f}) |"
                        f" {size / 1e6:.1f} ({ratio:.0%}){'' if lossless else ', lossy'} |")
                raw.append({"compression": c, "config": cfg, "write_s": t, "bytes": size, "lossless": lossless})
            print(row)
        if args.json:
            with open(args.json, "w") as f:
                json.dump(raw, f, indent=1)

if __name__ == "__main__":
    main()
