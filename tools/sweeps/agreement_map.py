#!/usr/bin/env python3
"""Cross-engine agreement map of a sweep whose grid has a robot-file axis.

usage: tools/sweeps/agreement_map.py DIR/results.csv SPEC.json OUT.png

`zmpctl sweep` draws its heatmaps and agreement map over numeric axes; a grid over "robot" (robot
files) is not numeric, so its figures cannot be drawn there. This script maps each robot file to its
ankle half-spacing x_f (the x of the joint named left_ankle, as the file gives it) and draws, for
every (slope, x_f) point, whether the backends agree: all step (every check met), all fall, they
differ, or a run gave no outcome; each backend's outcome is written at the point (s: stepped,
f: fell, u: ran to the end without meeting the checks, t: killed at the wall-time limit, x: other). Needs gnuplot; only the standard library.
"""
import csv
import json
import os
import subprocess
import sys
import tempfile


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    results, spec_path, png = sys.argv[1:]
    spec = json.load(open(spec_path))
    scenario = os.path.join(os.path.dirname(spec_path), spec["scenario"])
    xf = {}
    rows = list(csv.DictReader(open(results)))
    for r in rows:
        f = r["robot"]
        if f not in xf:
            doc = json.load(open(os.path.join(os.path.dirname(scenario), f)))
            xf[f] = next(j["anchor_m"][0] for j in doc["joints"] if j["name"] == "left_ankle")
    points = {}
    for r in rows:
        key = (float(r["environment.slope_rad"]), xf[r["robot"]])
        code = ("s" if r["exit_code"] == "0" else "f" if r["fell"] == "1" else "t" if r["status"] == "timeout"
                else "u" if r["status"] == "unmet" else "x")
        points.setdefault(key, {})[r["backend"]] = code
    backends = spec["backends"]
    with tempfile.TemporaryDirectory() as tmp:
        data = os.path.join(tmp, "points.dat")
        with open(data, "w") as d:
            for (slope, x), by in sorted(points.items()):
                codes = [by.get(b, "?") for b in backends]
                kind = (3 if any(c in "?tx" for c in codes) else 0 if all(c == "s" for c in codes)
                        else 1 if all(c == "f" for c in codes) else 2)
                label = " ".join(f"{b}:{c}" for b, c in zip(backends, codes))
                d.write(f'{slope} {x} {kind} "{label}"\n')
        gp = os.path.join(tmp, "map.gp")
        with open(gp, "w") as g:
            g.write(f"""set terminal pngcairo size 900,520 font ',11' noenhanced
set output '{png}'
set title 'stepping.json, cross-engine agreement ({" vs ".join(backends)})'
set xlabel 'environment.slope_rad'
set ylabel 'x_f (m), robot file'
set xrange [-0.4:0.4]
set yrange [0.06:0.11]
set key outside right
plot '{data}' using 1:($3==0?$2:1/0) with points pt 5 ps 5 lc rgb '#2ca02c' title 'all step', \\
     '{data}' using 1:($3==1?$2:1/0) with points pt 5 ps 5 lc rgb '#7f7f7f' title 'all fall', \\
     '{data}' using 1:($3==2?$2:1/0) with points pt 5 ps 5 lc rgb '#d62728' title 'differ', \\
     '{data}' using 1:($3==3?$2:1/0) with points pt 4 ps 5 lc rgb '#000000' title 'no outcome', \\
     '{data}' using 1:($2+0.006):4 with labels font ',9' notitle
""")
        subprocess.run(["gnuplot", gp], check=True)
    for (slope, x), by in sorted(points.items()):
        print(f"slope {slope:+.2f} x_f {x:.3f}: " + ", ".join(f"{b} {by.get(b, '?')}" for b in backends))


if __name__ == "__main__":
    main()
