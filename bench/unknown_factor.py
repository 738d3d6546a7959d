#!/usr/bin/env python3
"""Issue 18 part 5: the effect of a rule for unknown frontier voxels (`--unknown-rule fixed`: the
factor `--unknown-factor F` on every ray; `frontier`: F x the incidence at the frontier where no
mesh surface explains the voxel) against scoring them as occupied ones (`--unknown-rule occupied`:
mesh normal, crease rule: 0.2 under an overhang), on every scene, side by side on the same
candidate seeds.

  bench/unknown_factor.py OUT_DIR [--rule fixed] [--factor 1] [--seeds 1,2] [--scenes s1,s2,...] [--report-only]

Per scene and candidate seed: one graph as today and one with the factor (plan3d graph --seed S),
then plan3d bench on each at the scene's budget (depth-noise seed 1) with --methods (default:
the portfolio, plan3d plan's default). A setting
wins on a scene only where its minimum over the seeds beats the other's maximum; otherwise tie.
Writes OUT_DIR/SCENE/seedS_{today,unknownF}/ (bench.txt, results.csv) and OUT_DIR/summary.md
(--summary names another).
Resumes: a run whose results.csv is there is skipped. Graphs go to a temporary folder.
The first study's runs under the occupied rule ("today", before the rule had a name) were taken
from bench/protocol.py's cells of the same graph seed, noise seed 1 and budget (the same command
on the same graph, so the same plan and evaluation: the house's cells agree to the last digit);
those files are kept, and new ones are run with --unknown-rule occupied.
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


def label_of(rule, factor):
    """The run folder's label: 'today' for the occupied rule (its name in the first study)."""
    if rule is None:
        return "today"
    return ("unknown" if rule == "fixed" else rule) + f"{factor:g}"


def one_run(scene, budget, seed, rule, factor, methods, out, tmp):
    label = label_of(rule, factor)
    cell = os.path.join(out, short(scene), f"seed{seed}_{label}")
    if not os.path.exists(os.path.join(cell, "results.csv")):
        os.makedirs(cell, exist_ok=True)
        graph = os.path.join(tmp, f"{short(scene)}_{seed}_{label}.bin")
        cmd = [os.path.join(BIN, "plan3d"), "graph", "--scene", scene_path(scene), "--seed", str(seed), "--out", graph]
        cmd += ["--unknown-rule", rule or "occupied"]
        if rule is not None:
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
    ap.add_argument("--rule", choices=["fixed", "crease", "frontier"], default="fixed")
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
    rule_text = {"fixed": f"scored with incidence factor {a.factor:g}",
                 "crease": f"scored with {a.factor:g} instead of the crease factor where no mesh surface explains them",
                 "frontier": f"scored with {a.factor:g} x the incidence at the frontier where no mesh surface explains them"}
    name = label_of(a.rule, a.factor).replace(f"{a.factor:g}", f" {a.factor:g}")
    md = [f"Unknown frontier voxels {rule_text[a.rule]} (`--unknown-rule {a.rule} --unknown-factor {a.factor:g}`, "
          f"'{name}') against scoring them as occupied voxels (mesh normal, crease rule; 'today'), on candidate seeds {seeds}, "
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
            for rule in (None, a.rule):
                for seed in seeds:
                    cell = os.path.join(a.out, short(scene), f"seed{seed}_{label_of(rule, a.factor)}")
                    if a.report_only and not os.path.exists(os.path.join(cell, "results.csv")):
                        complete = False
                        continue
                    runs[(rule, seed)] = one_run(scene, budget, seed, rule, a.factor, a.methods, a.out, tmp)
            if not complete:
                md += [f"`{short(scene)}` at {budget} m: not complete.", ""]
                continue
            md += [f"`{short(scene)}` at {budget} m:", "",
                   "| method | scoring | F-score | precision | recall | objective | F verdict |",
                   "|---|---|---|---|---|---|---|"]
            # Methods every run has (a scene run with fewer --methods has fewer rows).
            methods = [m for m in runs[(None, seeds[0])] if all(m in r for r in runs.values())]
            for method in methods:
                for rule in (None, a.rule):
                    vals = {m: [runs[(rule, s)][method][m] for s in seeds] for m in METRICS}
                    other = [runs[(None if rule is not None else a.rule, s)][method]["fscore"] for s in seeds]
                    v = verdict(vals["fscore"], other) if rule is not None else ""
                    md.append(f"| {method} | {'today' if rule is None else name} | "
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
