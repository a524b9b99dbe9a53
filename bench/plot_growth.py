#!/usr/bin/env python3
"""Cost growth plots from bench/run.py --json output: trace time against object count
(growth-spheres-*) and against windowed-light count (lights-*), phong and POV-Ray, medians.

  bench/plot_growth.py build-perf/bench-results.json docs/
"""
import json
import os
import statistics
import subprocess
import sys


def main():
    results = json.load(open(sys.argv[1]))
    out = sys.argv[2] if len(sys.argv) > 2 else "docs"
    os.makedirs(out, exist_ok=True)
    series = {"objects": ("growth-spheres-", "spheres (+ plane), 1 light"),
              "lights": ("lights-", "windowed lights (r0 = 1.5) over 400 spheres")}
    for key, (prefix, label) in series.items():
        rows = []
        for name, r in results.items():
            if not name.startswith(prefix):
                continue
            count = int(name[len(prefix):])
            # phong's own trace (trace_bench, bench/run.py) where measured, else the last of a
            # batch's: a single run's trace shares the CPU with OpenImageIO loading, a batch's
            # with the previous image's write.
            ph = statistics.median(p.get("own_trace", p.get("batch_trace", p["trace"])) for p in r["phong"])
            whole = statistics.median(p["wall"] for p in r["phong"])
            pov = statistics.median(p["trace"] for p in r["pov"]) if r["pov"] else float("nan")
            rows.append((count, ph, whole, pov))
        rows.sort()
        if not rows:
            continue
        data = os.path.join(out, f"growth-{key}.dat")
        with open(data, "w") as f:
            f.write("# count phong_trace_s phong_wall_s povray_trace_s\n")
            for r in rows:
                f.write(" ".join(str(x) for x in r) + "\n")
        gp = f"""set terminal pngcairo size 800,500
set output '{os.path.join(out, f"growth-{key}.png")}'
set logscale xy
set xlabel 'number of {label}'
set ylabel 'seconds, 1920x1080, 2 threads (median)'
set key left top
set grid
plot '{data}' using 1:2 with linespoints pt 7 title 'phong trace', \\
     '{data}' using 1:3 with linespoints pt 6 title 'phong whole process', \\
     '{data}' using 1:4 with linespoints pt 5 title 'POV-Ray trace'
"""
        subprocess.run(["gnuplot"], input=gp, text=True, check=True)


if __name__ == "__main__":
    main()
