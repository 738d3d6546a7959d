#!/usr/bin/env python3
"""Issue 18's comparison protocol for one scene: every method at the budgets where the informed
methods reach about 40% and 75% of their saturated objective, and at the saturating one; every
cell the mean and min-max over candidate seeds x depth-noise seeds; a method is bold only where
its minimum beats every other method's maximum, otherwise the leaders are a tie.

  bench/protocol.py SCENE OUT_DIR [--seeds 1,2,3] [--noise-seeds 1,2] [--budgets B1,B2,B3]
                    [--methods m1,m2,...] [--add-methods m1,...] [--redo-methods m1,...]
                    [--grid 50,100,...] [--report-only]
  bench/protocol.py --self-test      # the bold / tie rule on made-up cells

Steps (each skipped when its output is already there, so an interrupted run resumes):
  1. the objective curve of the informed methods on seed 1 over --grid (bench_planner), from
     which the budgets are found (unless --budgets gives them; --budgets-only stops there);
  2. per candidate seed, one graph (plan3d graph --seed S);
  3. per seed, noise seed and budget, plan3d bench on that graph (P / R / F, objective); one bench
     per seed and budget plans each method once and evaluates it under every noise seed still
     missing (--more-noise-seeds: the plans do not depend on it);
     --add-methods runs more methods into each cell's added/ folder afterwards (the same graph,
     seeds and budget; e.g. the MILPs, `milp,milp+improved`, on a finished run; CBC's 60 s limit
     is wall-clock time, so run them alone on the cores, or the MILP gets less help), and the report
     reads them with the cell's own rows (every cell must have them, else it stops);
     --redo-methods re-runs methods of the run into each cell's redo/ folder (e.g. the patterns
     after a change to them: `circle,meander,hemisphere`), whose rows replace the cell's own rows
     of the same name (the graph methods' rows, which do not depend on them, stay);
  4. OUT_DIR/protocol.md and protocol.txt: the tables and the verdicts.
Needs a Release build (build/bin).
"""
import argparse
import csv
import os
import re
import statistics
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BIN = os.path.join(ROOT, "build", "bin")
INFORMED = ["portfolio", "cost-benefit+improved", "greedy-tour+improved", "recursive+improved"]
DEFAULT_METHODS = [
    "circle", "meander", "hemisphere",
    "greedy", "greedy+improved", "cost-benefit", "cost-benefit+improved",
    "greedy-tour", "greedy-tour+improved", "recursive", "recursive+improved", "portfolio",
]
METRICS = ["fscore", "precision", "recall", "objective"]


def run(cmd, log):
    print("+ " + " ".join(cmd), flush=True)
    with open(log + ".tmp", "w") as out:
        subprocess.run(cmd, stdout=out, stderr=subprocess.STDOUT, check=True, cwd=ROOT)
    os.replace(log + ".tmp", log)


def graph_file(scene, out, seed, allow_run=True):
    """The candidate graph of this seed (plan3d graph --seed), built once."""
    graph = os.path.join(out, f"graph_seed{seed}.bin")
    if not os.path.exists(graph) and allow_run:
        run([os.path.join(BIN, "plan3d"), "graph", "--scene", scene, "--seed", str(seed), "--out", graph], graph + ".log")
    return graph


def objective_curve(scene, out, grid, allow_run=True):
    """{method: {budget: objective}} from bench_planner's CSV (seed 1's graph)."""
    curve_dir = os.path.join(out, "curve")
    log = os.path.join(curve_dir, "bench_planner.txt")
    if not os.path.exists(log) and not allow_run:
        sys.exit(f"protocol: --report-only, but {log} is missing")
    os.makedirs(curve_dir, exist_ok=True)
    if not os.path.exists(log):
        run([os.path.join(BIN, "bench_planner"), "--scene", scene, "--graph", graph_file(scene, out, 1),
             "--parts", "budgets", "--methods",
             ",".join(INFORMED), "--budgets", ",".join(str(b) for b in grid), "--out", curve_dir], log)
    csvs = [f for f in os.listdir(curve_dir) if f.endswith(".csv")]
    if len(csvs) != 1:
        sys.exit(f"protocol: expected one CSV in {curve_dir}, found {csvs}")
    curve = {}
    with open(os.path.join(curve_dir, csvs[0])) as f:
        for row in csv.DictReader(f):
            curve.setdefault(row["method"], {})[float(row["budget_m"])] = float(row["objective"])
    return curve


def find_budgets(curve):
    """The budgets where the informed methods' mean objective reaches 40% and 75% of its largest
    value on the grid, and 98% (saturated): interpolated linearly between the grid's budgets and
    rounded to 10 m (a coarse grid's next point can be far past the share)."""
    budgets = sorted(next(iter(curve.values())).keys())
    mean = {b: statistics.mean(curve[m][b] for m in curve) for b in budgets}
    top = max(mean.values())

    def pick(share):
        target = share * top
        if mean[budgets[0]] >= target:
            return budgets[0]
        for lo, hi in zip(budgets, budgets[1:]):
            if mean[hi] >= target:
                b = lo + (hi - lo) * (target - mean[lo]) / (mean[hi] - mean[lo])
                return max(budgets[0], round(b / 10.0) * 10.0)
        return budgets[-1]

    return [pick(0.40), pick(0.75), pick(0.98)], mean, top


ADDED = "added"  # a cell's sub-folder for --add-methods
REDO = "redo"  # a cell's sub-folder for --redo-methods: its rows replace the cell's own


def cell_results(cell):
    """[(method label, {metric: value})] of one cell: its own results.csv and, where there, the
    methods added later (added/results.csv). A method in both is an error. Rows re-run later
    (redo/results.csv) replace the rows of the same name, which must exist."""
    out = []
    for path in [os.path.join(cell, "results.csv"), os.path.join(cell, ADDED, "results.csv")]:
        if not os.path.exists(path):
            continue
        with open(path) as f:
            for r in csv.DictReader(f):
                if any(r["method"] == m for m, _ in out):
                    sys.exit(f"protocol: {path} repeats method {r['method']!r}")
                out.append((r["method"], {m: float(r[m]) for m in METRICS}))
    redo = os.path.join(cell, REDO, "results.csv")
    if os.path.exists(redo):
        with open(redo) as f:
            for r in csv.DictReader(f):
                at = [i for i, (m, _) in enumerate(out) if m == r["method"]]
                if not at:
                    sys.exit(f"protocol: {redo} re-runs {r['method']!r}, which the cell does not have")
                out[at[0]] = (r["method"], {m: float(r[m]) for m in METRICS})
    return out


def bench_cell(scene, graph, seed, noises, budget, methods, out_dirs):
    """One bench: plans each method once and evaluates it under every noise seed, into that
    seed's folder (the plans do not depend on the noise seed; the first folder's bench.txt is
    the run's log and counts its time)."""
    for d in out_dirs:
        os.makedirs(d, exist_ok=True)
    more = ["--more-noise-seeds", ",".join(str(n) for n in noises[1:]), "--more-out", ",".join(out_dirs[1:])]
    run([os.path.join(BIN, "plan3d"), "bench", "--scene", scene, "--graph", graph, "--seed", str(seed),
         "--noise-seed", str(noises[0]), "--budget-m", f"{budget:g}", "--methods", ",".join(methods),
         "--chart-milp-time", "1", "--budget-fractions", "1", "--out", out_dirs[0]] + (more if noises[1:] else []),
        os.path.join(out_dirs[0], "bench.txt"))


def cell_dir(out, seed, noise, budget):
    return os.path.join(out, f"seed{seed}_noise{noise}_{budget:g}m")


def bench_runs(scene, out, seeds, noise_seeds, budgets, methods, added=(), allow_run=True, redo=()):
    for seed in seeds:
        graph = graph_file(scene, out, seed, allow_run)
        for budget in budgets:
            for to_run, sub in [(methods, ()), (added, (ADDED,)), (redo, (REDO,))]:
                missing = [n for n in noise_seeds
                           if not os.path.exists(os.path.join(cell_dir(out, seed, n, budget), *sub, "results.csv"))]
                if to_run and missing:
                    if not allow_run:
                        sys.exit(f"protocol: --report-only, but {cell_dir(out, seed, missing[0], budget)} lacks "
                                 f"{os.path.join(*sub, 'results.csv')}")
                    bench_cell(scene, graph, seed, missing, budget, to_run,
                               [os.path.join(cell_dir(out, seed, n, budget), *sub) for n in missing])
    rows = []  # (seed, noise, budget, method label, {metric: value})
    for seed in seeds:
        for noise in noise_seeds:
            for budget in budgets:
                rows += [(seed, noise, budget, m, v) for m, v in cell_results(cell_dir(out, seed, noise, budget))]
    return rows


def verdicts(cells, metric):
    """Per method: 'bold' if its min beats every other's max, 'tie' if its max reaches the best
    min-max range of another leader, else ''."""
    lo = {m: min(v[metric]) for m, v in cells.items()}
    hi = {m: max(v[metric]) for m, v in cells.items()}
    out = {}
    for m in cells:
        others = [hi[o] for o in cells if o != m]
        if others and lo[m] > max(others):
            out[m] = "bold"
    if not out:
        # No method is outside the others' spread: the leaders (whose range reaches the best
        # minimum) tie.
        best_lo = max(lo.values())
        for m in cells:
            if hi[m] >= best_lo:
                out[m] = "tie"
    return out


def compare(ours, rival):
    """'beats' if every run of ours is above every run of the rival, 'loses to' if every one is
    below, else 'ties' (the two spreads overlap)."""
    if min(ours) > max(rival):
        return "beats"
    if max(ours) < min(rival):
        return "loses to"
    return "ties"


def cells_at(rows, budget):
    """{method: {metric: [values over the runs]}} at one budget."""
    cells = {}
    for seed, noise, b, method, values in rows:
        if b != budget:
            continue
        c = cells.setdefault(method, {m: [] for m in METRICS})
        for m in METRICS:
            c[m].append(values[m])
    return cells


def self_test():
    """The bold/tie rule on made-up cells: a method outside every other's range is bold; an
    overlap is a tie of the leaders; a method whose range stays below the best minimum is neither."""
    cells = {"a": {"fscore": [90.0, 91.0]}, "b": {"fscore": [85.0, 89.9]}, "c": {"fscore": [70.0, 71.0]}}
    assert verdicts(cells, "fscore") == {"a": "bold"}, verdicts(cells, "fscore")
    cells["b"]["fscore"] = [85.0, 90.5]
    assert verdicts(cells, "fscore") == {"a": "tie", "b": "tie"}, verdicts(cells, "fscore")
    cells["b"]["fscore"] = [89.0, 90.0]  # touches a's minimum: not outside it
    assert verdicts(cells, "fscore") == {"a": "tie", "b": "tie"}, verdicts(cells, "fscore")
    # Budgets interpolated on the mean curve (top 11000): 40% at the first point already, 75%
    # between 100 and 150 m, 98% between 150 and 300 m.
    curve = {"a": {50.0: 4000, 100.0: 8000, 150.0: 10000, 300.0: 11000},
             "b": {50.0: 5000, 100.0: 7000, 150.0: 10000, 300.0: 11000}}
    assert find_budgets(curve)[0] == [50.0, 120.0, 270.0], find_budgets(curve)[0]
    assert compare([2, 3], [1, 1.9]) == "beats" and compare([1, 2], [2, 3]) == "ties"
    assert compare([1, 1.5], [2, 3]) == "loses to"
    # A cell's added methods are read with its own; a method in both is refused.
    import tempfile

    def refused(cell, why):
        try:
            cell_results(cell)
        except SystemExit:
            return
        raise AssertionError(why)

    with tempfile.TemporaryDirectory() as cell:
        os.makedirs(os.path.join(cell, ADDED))
        head = "method," + ",".join(METRICS) + "\n"
        open(os.path.join(cell, "results.csv"), "w").write(head + "cost-benefit,90,80,70,100\n")
        open(os.path.join(cell, ADDED, "results.csv"), "w").write(head + "milp,91,81,71,101\n")
        assert [m for m, _ in cell_results(cell)] == ["cost-benefit", "milp"], cell_results(cell)
        open(os.path.join(cell, ADDED, "results.csv"), "w").write(head + "cost-benefit,91,81,71,101\n")
        refused(cell, "a method in both results files was accepted")
        # A re-run row replaces the cell's own; one the cell does not have is refused.
        os.remove(os.path.join(cell, ADDED, "results.csv"))
        os.makedirs(os.path.join(cell, REDO))
        open(os.path.join(cell, REDO, "results.csv"), "w").write(head + "cost-benefit,50,40,30,20\n")
        assert cell_results(cell) == [("cost-benefit", dict(zip(METRICS, [50.0, 40.0, 30.0, 20.0])))], cell_results(cell)
        open(os.path.join(cell, REDO, "results.csv"), "w").write(head + "small circle,50,40,30,20\n")
        refused(cell, "a re-run of a method the cell lacks was accepted")
    # One bench per candidate seed and budget covers the noise cells still missing; a resumed run
    # benches only those (here: noise 2 of seed 1 at 100 m was already done).
    global bench_cell, graph_file
    calls = []

    def fake_bench(scene, graph, seed, noises, budget, methods, out_dirs):
        calls.append((seed, tuple(noises), budget, tuple(methods)))
        for d in out_dirs:
            os.makedirs(d, exist_ok=True)
            open(os.path.join(d, "results.csv"), "w").write(head + f"{methods[0]},1,2,3,4\n")

    real = bench_cell, graph_file
    bench_cell, graph_file = fake_bench, lambda scene, out, seed, allow_run=True: f"g{seed}"
    try:
        with tempfile.TemporaryDirectory() as out:
            fake_bench("s", "g1", 1, [2], 100.0, ["cost-benefit"], [cell_dir(out, 1, 2, 100.0)])
            calls.clear()
            rows = bench_runs("s", out, [1, 2], [1, 2], [100.0, 200.0], ["cost-benefit"], added=["milp"])
            expect = [(1, (1,), 100.0, ("cost-benefit",)), (1, (1, 2), 100.0, ("milp",)),
                      (1, (1, 2), 200.0, ("cost-benefit",)), (1, (1, 2), 200.0, ("milp",)),
                      (2, (1, 2), 100.0, ("cost-benefit",)), (2, (1, 2), 100.0, ("milp",)),
                      (2, (1, 2), 200.0, ("cost-benefit",)), (2, (1, 2), 200.0, ("milp",))]
            assert calls == expect, calls
            assert len(rows) == 2 * 2 * 2 * 2, len(rows)  # every cell: its own row and the added one
            calls.clear()
            bench_runs("s", out, [1, 2], [1, 2], [100.0, 200.0], ["cost-benefit"], added=["milp"])
            assert calls == [], calls  # all done: nothing runs again
    finally:
        bench_cell, graph_file = real
    # The cost line: cells sum their benches; the slowest is a single bench (here the added one,
    # which planned for both noise cells and logged 0 s in the second).
    with tempfile.TemporaryDirectory() as out:
        for noise, added in [(1, 300), (2, 0)]:
            cell = cell_dir(out, 1, noise, 100.0)
            os.makedirs(os.path.join(cell, ADDED))
            open(os.path.join(cell, "bench.txt"), "w").write("wrote results (200 s)\n")
            open(os.path.join(cell, ADDED, "bench.txt"), "w").write(f"wrote results ({added} s)\n")
        line = timing(out, [1], [1, 2], [100.0])
        assert "2 cells 700 s (slowest bench 300 s)" in line, line
    print("protocol: self-test passed")


def fmt(values, decimals):
    return f"{statistics.mean(values):.{decimals}f} ({min(values):.{decimals}f} to {max(values):.{decimals}f})"


def last_seconds(path, pattern):
    """The seconds a step's log reports at its end (e.g. 'wrote ... (63 s)'), or None."""
    if not os.path.exists(path):
        return None
    found = re.findall(pattern, open(path).read())
    return float(found[-1]) if found else None


def timing(out, seeds, noise_seeds, budgets):
    """The protocol's own cost on this machine, from its steps' logs: graphs, curve, cells."""
    graphs = [last_seconds(os.path.join(out, f"graph_seed{s}.bin.log"), r"\(([0-9.]+) s total\)") for s in seeds]
    curve = last_seconds(os.path.join(out, "curve", "bench_planner.txt"), r"\(([0-9.]+) s total\)")

    def cell_benches(cell):
        """A cell's bench, then the benches of methods added to it or re-run later (None where
        not run). A bench that wrote several noise seeds' folders logs its whole time in the
        first folder and 0 s in the others."""
        return [last_seconds(os.path.join(cell, *sub, "bench.txt"), r"\(([0-9.]+) s\)\s*$")
                for sub in [(), (ADDED,), (REDO,)]]

    benches = [cell_benches(os.path.join(out, f"seed{s}_noise{n}_{b:g}m"))
               for s in seeds for n in noise_seeds for b in budgets]
    cells = [None if own is None else own + sum(t or 0 for t in later) for own, *later in benches]
    slowest = max((t for b in benches for t in b if t), default=0)
    known = [t for t in graphs + [curve] + cells if t is not None]
    missing = len(graphs) + 1 + len(cells) - len(known)
    # The slowest single bench, not cell: a bench of added methods may plan for two cells.
    line = (f"Its cost on this machine (from the steps' logs): graphs {sum(t for t in graphs if t):.0f} s, "
            f"objective curve {curve or 0:.0f} s, {len(cells)} cells {sum(t for t in cells if t):.0f} s "
            f"(slowest bench {slowest:.0f} s); total {sum(known) / 60:.1f} min")
    return line + (f" ({missing} steps without a time in their log)." if missing else ".")


def scoring_note(out, seeds):
    """The graphs' rule for unknown voxels, from plan3d graph's log ('' for graphs made before the
    log named it, which scored unknown voxels as occupied ones: rule occupied)."""
    rules = set()
    for s in seeds:
        log = os.path.join(out, f"graph_seed{s}.bin.log")
        found = re.findall(r"unknown voxels: rule (\w+), factor ([0-9.]+)", open(log).read()) if os.path.exists(log) else []
        if found:
            rules.add(found[-1])
    if not rules:
        return ""
    if len(rules) > 1:
        sys.exit(f"protocol: the graphs in {out} were scored with different unknown-voxel rules: {sorted(rules)}")
    rule, factor = rules.pop()
    return f" Graphs scored with unknown-voxel rule {rule}, factor {factor} (`plan3d graph` logs)."


def redo_note(out, seeds, noise_seeds, budgets):
    """What the cells' redo/ folders replaced: in every cell or in none (a mix would compare a
    method's old rows in some runs with its new ones in others)."""
    redone = {}
    for s in seeds:
        for n in noise_seeds:
            for b in budgets:
                path = os.path.join(out, f"seed{s}_noise{n}_{b:g}m", REDO, "results.csv")
                if os.path.exists(path):
                    with open(path) as f:
                        redone[(s, n, b)] = [r["method"] for r in csv.DictReader(f)]
    total = len(seeds) * len(noise_seeds) * len(budgets)
    if not redone:
        return ""
    if len(redone) != total or len({tuple(m) for m in redone.values()}) != 1:
        sys.exit(f"protocol: {len(redone)} of {total} cells have re-run rows (redo/), or not the same methods: "
                 "finish --redo-methods")
    return (f" The rows of {', '.join(next(iter(redone.values())))} were re-run in every cell (redo/, "
            f"--redo-methods) after a change to them, replacing the first run's.")


def added_note(out, seeds, noise_seeds, budgets):
    """Which rows were added later (added/, --add-methods), and how they were planned."""
    added, shared = set(), True
    for s in seeds:
        for n in noise_seeds:
            for b in budgets:
                folder = os.path.join(cell_dir(out, s, n, b), ADDED)
                if os.path.exists(os.path.join(folder, "results.csv")):
                    with open(os.path.join(folder, "results.csv")) as f:
                        added.update(r["method"] for r in csv.DictReader(f))
                    # The later noise seeds' folders say when the first one's run planned them.
                    log = os.path.join(folder, "bench.txt")
                    if n != noise_seeds[0] and not (os.path.exists(log) and "planned in the run writing" in open(log).read()):
                        shared = False
    if not added:
        return ""
    how = ("each plan made once per candidate seed and budget and evaluated under every noise seed" if shared
           else "planned in each cell")
    return f" The rows of {', '.join(sorted(added))} were added later (added/, --add-methods), {how}."


def report(scene, out, rows, budgets, seeds, noise_seeds, budget_note):
    md = [f"Scene `{scene}`: every cell the mean (min-max) over candidate seeds {seeds} x depth-noise seeds "
          f"{noise_seeds} ({len(seeds) * len(noise_seeds)} runs). **Bold**: its minimum beats every other "
          f"method's maximum; *tie*: no method is outside the others' spread, and this one's range reaches "
          f"the best minimum. {budget_note}{scoring_note(out, seeds)}{redo_note(out, seeds, noise_seeds, budgets)}"
          f"{added_note(out, seeds, noise_seeds, budgets)}",
          ""]
    claims = []
    for budget in budgets:
        cells = cells_at(rows, budget)
        expected = len(seeds) * len(noise_seeds)
        short = [m for m, c in cells.items() if len(c["fscore"]) != expected]
        if short:
            sys.exit(f"protocol: at {budget:g} m, methods {short} lack runs")
        f_verdict = verdicts(cells, "fscore")
        o_verdict = verdicts(cells, "objective")
        md += [f"Budget {budget:g} m:", "", "| method | F-score | precision | recall | objective |", "|---|---|---|---|---|"]
        for method, c in cells.items():
            f = fmt(c["fscore"], 2)
            f = f"**{f}**" if f_verdict.get(method) == "bold" else (f"{f} *tie*" if f_verdict.get(method) == "tie" else f)
            o = fmt(c["objective"], 1)
            o = f"**{o}**" if o_verdict.get(method) == "bold" else (f"{o} *tie*" if o_verdict.get(method) == "tie" else o)
            md.append(f"| {method} | {f} | {fmt(c['precision'], 2)} | {fmt(c['recall'], 2)} | {o} |")
        md.append("")
        # The paper's claim: recursive greedy above greedy and cost-benefit at equal budget, as
        # published and with equal help; a win only outside the spread.
        for suffix in ["", " +improved"]:
            ours = cells.get("recursive greedy (ours)" + suffix)
            if not ours:
                continue
            for rival in ["next best view", "cost-benefit"]:
                r = cells.get(rival + suffix)
                if not r:
                    continue
                for metric in ["fscore", "objective"]:
                    word = compare(ours[metric], r[metric])
                    claims.append(f"{budget:g} m, {metric}: recursive greedy{suffix} {word} {rival}{suffix} "
                                  f"({fmt(ours[metric], 2)} vs {fmt(r[metric], 2)})")
    md += ["The paper's claim (recursive greedy above next best view and cost-benefit at equal budget), "
           "by the same rule:", ""] + [f"- {c}" for c in claims] + [""]
    md += [timing(out, seeds, noise_seeds, budgets), ""]
    text = "\n".join(md)
    for name in ["protocol.md", "protocol.txt"]:
        with open(os.path.join(out, name + ".tmp"), "w") as f:
            f.write(text)
        os.replace(os.path.join(out, name + ".tmp"), os.path.join(out, name))
    print(text)


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--seeds", default="1,2,3")
    ap.add_argument("--noise-seeds", default="1,2")
    ap.add_argument("--budgets", default="")
    ap.add_argument("--methods", default=",".join(DEFAULT_METHODS))
    ap.add_argument("--add-methods", default="", help="more methods, run into each cell's added/ folder")
    ap.add_argument("--redo-methods", default="", help="methods re-run into each cell's redo/ folder, replacing "
                    "the cell's rows of the same name")
    ap.add_argument("--grid", default="50,100,150,200,300,450,600,900,1200,1500,2000,3000")
    ap.add_argument("--report-only", action="store_true")
    ap.add_argument("--budgets-only", action="store_true", help="find the budgets (step 1), print them, stop")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    seeds = [int(s) for s in a.seeds.split(",")]
    noise_seeds = [int(s) for s in a.noise_seeds.split(",")]
    for name, given in [("--seeds", seeds), ("--noise-seeds", noise_seeds)]:
        if len(set(given)) != len(given):
            sys.exit(f"protocol: {name} = {','.join(map(str, given))}: repeats a seed")
    if a.budgets:
        budgets = [float(b) for b in a.budgets.split(",")]
        note = "Budgets as given."
    else:
        budgets, mean, top = find_budgets(objective_curve(a.scene, a.out, [float(b) for b in a.grid.split(",")],
                                                             not a.report_only))
        note = (f"Budgets from the informed methods' mean objective curve on seed 1 (curve/), where it "
                f"reaches 40%, 75% and 98% of its largest value on the grid ({top:.1f}), interpolated: "
                f"{', '.join(f'{b:g} m' for b in budgets)}.")
    with open(os.path.join(a.out, "budgets.txt"), "w") as f:  # also for a run that stops before its report
        f.write(note + "\n")
    if a.budgets_only:
        print(note)
        return
    added = [m for m in a.add_methods.split(",") if m]
    both = sorted(set(added) & set(a.methods.split(",")))
    if both:  # refused before any bench runs, not after (cell_results would refuse the merge)
        sys.exit(f"protocol: --add-methods repeats --methods' {', '.join(both)}")
    redo = [m for m in a.redo_methods.split(",") if m]
    rows = bench_runs(a.scene, a.out, seeds, noise_seeds, budgets, a.methods.split(","), added, not a.report_only,
                      redo)
    report(a.scene, a.out, rows, budgets, seeds, noise_seeds, note)


if __name__ == "__main__":
    main()
