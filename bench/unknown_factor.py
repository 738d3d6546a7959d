#!/usr/bin/env python3
"""Issue 18 part 5: the effect of scoring unknown frontier voxels with a fixed incidence factor
(`--unknown-factor F`) instead of as occupied ones (mesh normal, crease rule: 0.2 under an
overhang), on every scene, side by side on the same candidate seeds.

  bench/unknown_factor.py OUT_DIR [--factor 1] [--seeds 1,2] [--scenes s1,s2,...] [--report-only]

Per scene and candidate seed: one graph as today and one with the factor (plan3d graph --seed S),
then plan3d bench on each at the scene's budget (depth-noise seed 1) with --methods (default:
the portfolio, plan3d plan's default). A setting
wins on a scene only where its minimum over the seeds beats the other's maximum; otherwise tie.
Writes OUT_DIR/SCENE/seedS_{today,unknownF}/ (bench.txt, results.csv) and OUT_DIR/summary.md
(--summary names another).
Resumes: a run whose results.csv is there is skipped. Graphs go to a temporary folder.
Today's run is taken from bench/protocol.py's cell of the same graph seed, noise seed 1 and budget
where there is one (docs/results/protocol/SCENE/seedS_noise1_Bm/results.csv): the same command on
the same graph, so the same plan and evaluation (the house's cells agree to the last digit).
"""
import argparse
import csv
import os
import shutil
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.environ.get("BIN", os.path.join(ROOT, "build", "bin"))
SHARED = os.environ.get("PLAN3D_SHARED_SCENES", os.path.join(ROOT, "..", "shared", "scenes"))
# Budget per scene: the protocol's 75% budget where docs/results/protocol has found it, the
# region studies' budgets for canopy and porch, else the paper-style tables' 900 m.
SCENES = [
    ("builtin:canopy", 300), ("builtin:porch", 150), ("builtin:house", 130), ("builtin:courtyard", 900),
    ("cj_rotterdam_twobuildings_m.obj", 380), ("cj_geores_lod3.obj", 770), ("builtin:street", 900),
    ("cj_munich_LOD2_4424_5482_solid.obj", 900), ("cj_delfshaven_block150.obj", 900),
    ("cj_denhaag_block150.obj", 900),
]
METRICS = ["fscore", "precision", "recall", "objective"]
# The rows' labels in results.csv of the methods this script may be given.
METHOD_LABELS = {"portfolio": "portfolio (best improved path)", "cost-benefit+improved": "cost-benefit +improved"}


def scene_path(name):
    return name if name.startswith("builtin:") else os.path.join(SHARED, name)


def short(name):
    return name.replace("builtin:", "").replace(".obj", "")


def run(cmd, log):
    print("+ " + " ".join(cmd), flush=True)
    with open(log + ".tmp", "w") as out:
        rc = subprocess.call(cmd, stdout=out, stderr=subprocess.STDOUT, cwd=ROOT)
    if rc != 0:
        sys.exit(f"failed ({rc}): {' '.join(cmd)}; see {log}.tmp")
    os.replace(log + ".tmp", log)


def one_run(scene, budget, seed, factor, methods, out, tmp):
    label = "today" if factor is None else f"unknown{factor:g}"
    cell = os.path.join(out, short(scene), f"seed{seed}_{label}")
    protocol_cell = os.path.join(ROOT, "docs", "results", "protocol", short(scene), f"seed{seed}_noise1_{budget:g}m")
    if factor is None and not os.path.exists(os.path.join(cell, "results.csv")) and \
            os.path.exists(os.path.join(protocol_cell, "results.csv")):
        os.makedirs(cell, exist_ok=True)
        with open(os.path.join(protocol_cell, "results.csv")) as f:
            lines = f.read().splitlines()
        keep = [METHOD_LABELS.get(m, m) for m in methods.split(",")]
        with open(os.path.join(cell, "results.csv"), "w") as f:
            f.write("\n".join([lines[0]] + [l for l in lines[1:] if l.split(",")[0] in keep]) + "\n")
        with open(os.path.join(cell, "bench.txt"), "w") as f:
            f.write(f"taken from {os.path.relpath(protocol_cell, ROOT)}/results.csv (bench/protocol.py, same graph "
                    f"seed, noise seed 1, budget {budget:g} m), rows: {', '.join(keep)}\n")
    if not os.path.exists(os.path.join(cell, "results.csv")):
        os.makedirs(cell, exist_ok=True)
        graph = os.path.join(tmp, f"{short(scene)}_{seed}_{label}.bin")
        cmd = [os.path.join(BIN, "plan3d"), "graph", "--scene", scene_path(scene), "--seed", str(seed), "--out", graph]
        if factor is not None:
            cmd += ["--unknown-factor", f"{factor:g}"]
        run(cmd, os.path.join(cell, "graph.txt"))
        run([os.path.join(BIN, "plan3d"), "bench", "--scene", scene_path(scene), "--graph", graph, "--seed", str(seed),
             "--noise-seed", "1", "--budget-m", f"{budget:g}", "--methods", methods, "--budget-fractions", "1",
             "--chart-milp-time", "1", "--out", cell], os.path.join(cell, "bench.txt"))
        os.remove(graph)
        for f in os.listdir(cell):  # the plans' pictures and JSON are not needed for the table
            if f.startswith("plan_") or f.endswith(".png"):
                os.remove(os.path.join(cell, f))
    with open(os.path.join(cell, "results.csv")) as f:
        return {r["method"]: {m: float(r[m]) for m in METRICS} for r in csv.DictReader(f)}


def span(values, decimals):
    mean = sum(values) / len(values)
    return f"{mean:.{decimals}f} ({min(values):.{decimals}f} to {max(values):.{decimals}f})"


def verdict(a, b):
    """a: the factor's values, b: today's. Higher is better."""
    if min(a) > max(b):
        return "**better**"
    if max(a) < min(b):
        return "worse"
    return "tie"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--factor", type=float, default=1.0)
    ap.add_argument("--seeds", default="1,2")
    ap.add_argument("--scenes", default="")
    ap.add_argument("--methods", default="portfolio")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--summary", default="summary.md", help="the table's file name in OUT_DIR")
    a = ap.parse_args()
    seeds = [int(s) for s in a.seeds.split(",")]
    wanted = [s for s in a.scenes.split(",") if s]
    scenes = [(s, b) for s, b in SCENES if not wanted or short(s) in wanted]
    tmp = tempfile.mkdtemp()
    md = [f"Unknown frontier voxels scored with incidence factor {a.factor:g} (`--unknown-factor {a.factor:g}`) "
          f"against today's scoring (as occupied voxels: mesh normal, crease rule), on candidate seeds {seeds}, "
          "depth-noise seed 1. Each cell: mean (min-max) over the seeds. **better** / worse: its minimum beats "
          "the other's maximum / its maximum is below the other's minimum; otherwise tie. Objectives are on each "
          "setting's own scale (the factor changes what a view is worth).", ""]
    try:
        for scene, budget in scenes:
            if not scene.startswith("builtin:") and not os.path.exists(scene_path(scene)):
                md += [f"`{short(scene)}`: not run, {scene_path(scene)} is not here.", ""]
                continue
            runs = {}
            complete = True
            for factor in (None, a.factor):
                for seed in seeds:
                    cell = os.path.join(a.out, short(scene), f"seed{seed}_{'today' if factor is None else f'unknown{factor:g}'}")
                    if a.report_only and not os.path.exists(os.path.join(cell, "results.csv")):
                        complete = False
                        continue
                    runs[(factor, seed)] = one_run(scene, budget, seed, factor, a.methods, a.out, tmp)
            if not complete:
                md += [f"`{short(scene)}` at {budget} m: not complete.", ""]
                continue
            md += [f"`{short(scene)}` at {budget} m:", "",
                   "| method | scoring | F-score | precision | recall | objective | F verdict |",
                   "|---|---|---|---|---|---|---|"]
            # Methods every run has (a scene run with fewer --methods has fewer rows).
            methods = [m for m in runs[(None, seeds[0])] if all(m in r for r in runs.values())]
            for method in methods:
                for factor in (None, a.factor):
                    vals = {m: [runs[(factor, s)][method][m] for s in seeds] for m in METRICS}
                    other = [runs[(None if factor is not None else a.factor, s)][method]["fscore"] for s in seeds]
                    v = verdict(vals["fscore"], other) if factor is not None else ""
                    md.append(f"| {method} | {'today' if factor is None else f'unknown {a.factor:g}'} | "
                              f"{span(vals['fscore'], 2)} | {span(vals['precision'], 2)} | {span(vals['recall'], 2)} | "
                              f"{span(vals['objective'], 0)} | {v} |")
            md.append("")
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    os.makedirs(a.out, exist_ok=True)
    with open(os.path.join(a.out, a.summary), "w") as f:
        f.write("\n".join(md) + "\n")
    print("\n".join(md))


if __name__ == "__main__":
    main()
