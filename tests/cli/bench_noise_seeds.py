#!/usr/bin/env python3
"""`plan3d bench --more-noise-seeds`: each plan is planned once and evaluated under every noise
seed. Each folder's table must be the one a separate run with that noise seed writes (all but
the planning time), and the two seeds' must differ (the seed reached the evaluation).
    bench_noise_seeds.py PLAN3D OUT_DIR"""
import csv
import os
import shutil
import subprocess
import sys

plan3d, out = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
common = ["bench", "--views", "6", "--width", "120", "--height", "90", "--focal", "69", "--candidates", "300",
          "--budget-m", "120", "--methods", "small circle,cost-benefit,cost-benefit+improved",
          "--budget-fractions", "1", "--local-search", "20", "--gt-spacing", "0.02"]
joint, extra, alone, alone1 = (os.path.join(out, d) for d in ("joint", "extra", "alone", "alone1"))
subprocess.run([plan3d] + common + ["--noise-seed", "1", "--more-noise-seeds", "2", "--more-out", extra,
                                    "--out", joint], check=True, stdout=subprocess.DEVNULL)
subprocess.run([plan3d] + common + ["--noise-seed", "2", "--out", alone], check=True, stdout=subprocess.DEVNULL)
subprocess.run([plan3d] + common + ["--noise-seed", "1", "--out", alone1], check=True, stdout=subprocess.DEVNULL)


def table(folder):
    with open(os.path.join(folder, "results.csv")) as f:
        return [{k: v for k, v in row.items() if k != "planning_s"} for row in csv.DictReader(f)]


errors = []
if table(extra) != table(alone):
    errors.append(f"noise seed 2 evaluated in the joint run:\n{table(extra)}\nalone:\n{table(alone)}")
if table(joint) != table(alone1):
    errors.append(f"noise seed 1 with a second seed:\n{table(joint)}\nalone:\n{table(alone1)}")
if [r["fscore"] for r in table(extra)] == [r["fscore"] for r in table(joint)]:
    errors.append("noise seeds 1 and 2 gave the same F-scores: the extra seed did not reach the evaluation")
if len(table(extra)) != 3:
    errors.append(f"expected 3 rows, got {len(table(extra))}")
log = open(os.path.join(extra, "bench.txt")).read()
if "noise seed 2" not in log or "(0 s)" not in log:
    errors.append("the extra folder's bench.txt does not name its seed or its (counted elsewhere) time:\n" + log)
if errors:
    sys.exit("\n".join(errors))
print("bench --more-noise-seeds: the same tables as separate runs")
