#!/usr/bin/env python3
"""How far the pattern baselines' captures look: for each pattern plan of a bench folder, its
captures' horizontal distance from the mesh's centre, their pitch, and the length of their
optical axis to the mesh's lowest point's level (the ground), against the evaluation's depth range.
A capture whose axis meets the ground beyond that range sees little or nothing there.

  bench/pattern_reach.py MESH.obj BENCH_DIR OUT.txt --range-m M   # M: FusionParams::max_distance_m
"""
import argparse
import glob
import json
import math
import os


def mesh_bounds(path):
    lo, hi = [math.inf] * 3, [-math.inf] * 3
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                p = [float(c) for c in line.split()[1:4]]
                lo = [min(a, b) for a, b in zip(lo, p)]
                hi = [max(a, b) for a, b in zip(hi, p)]
    return lo, hi


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mesh")
    ap.add_argument("bench_dir")
    ap.add_argument("out")
    ap.add_argument("--range-m", type=float, required=True,
                    help="the evaluation's depth range: the fusion's max_distance_m (given, not copied here)")
    a = ap.parse_args()
    lo, hi = mesh_bounds(a.mesh)
    centre = [(l + h) / 2 for l, h in zip(lo, hi)]
    lines = [f"Written by `bench/pattern_reach.py {a.mesh} {a.bench_dir} {a.out} --range-m {a.range_m:g}`.",
             f"Mesh bounds: {hi[0] - lo[0]:.0f} m x {hi[1] - lo[1]:.0f} m, {lo[2]:.1f} to {hi[2]:.1f} m high; "
             f"depth range {a.range_m:g} m.", "",
             "| plan | captures | distance from the centre (m) | pitch (deg) | axis to the ground (m) | "
             "captures whose axis meets the ground within range |", "|---|---|---|---|---|---|"]
    for name in ["small_circle", "large_circle", "small_meander", "large_meander", "small_hemisphere",
                 "large_hemisphere"]:
        path = os.path.join(a.bench_dir, f"plan_{name}.json")
        if not os.path.exists(path):
            continue
        views = [v for v in json.load(open(path))["viewpoints"] if v.get("type") == "capture"]
        if not views:
            lines.append(f"| {name} | 0 | | | | |")
            continue
        dist = [math.hypot(v["position"][0] - centre[0], v["position"][1] - centre[1]) for v in views]
        pitch = [-v["pitch_deg"] for v in views]  # degrees below the horizon
        axis = [(v["position"][2] - lo[2]) / math.sin(math.radians(p)) if p > 0 else math.inf
                for v, p in zip(views, pitch)]
        within = sum(d <= a.range_m for d in axis)
        lines.append(f"| {name} | {len(views)} | {min(dist):.0f} to {max(dist):.0f} | {min(pitch):.0f} to "
                     f"{max(pitch):.0f} | {min(axis):.0f} to {max(axis):.0f} | {within} |")
    with open(a.out + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(a.out + ".tmp", a.out)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
