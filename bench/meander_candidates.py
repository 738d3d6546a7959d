#!/usr/bin/env python3
"""The cells of bench/meander_candidates.sh (the small meander's views among the candidates)
against the protocol's cells of the same candidate seed, budget and depth-noise seed: per cell
and method the F-score and objective without and with them; per budget, over the runs there,
the mean (min-max) and bench/protocol.py's rule (a win only where every run of one is above
every run of the other).

  bench/meander_candidates.py PROTOCOL_DIR OUT_DIR
"""
import glob
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from protocol import cell_results, compare, fmt  # noqa: E402  (the protocol's own reading and rule)

MEANDER = "small meander"
PLANNERS = ["portfolio (best improved path)", "recursive greedy (ours) +improved", "cost-benefit +improved"]


def graph_line(path):
    if not os.path.exists(path):
        return "(no log)"
    lines = [l.strip() for l in open(path) if l.startswith("graph:")]
    return lines[-1] if lines else "(no graph line)"


def main():
    protocol, out = sys.argv[1], sys.argv[2]
    pattern = re.compile(r"seed(\d+)_noise(\d+)_(\d+(?:\.\d+)?)m$")
    cells = []
    for c in glob.glob(os.path.join(out, "seed*_noise*_*m")):
        m = pattern.search(c)
        if m and os.path.exists(os.path.join(c, "results.csv")):
            cells.append((float(m.group(3)), int(m.group(1)), int(m.group(2)), c))
    cells.sort()
    print(f"The small meander's views as candidates (plan3d graph --meander-candidates) against the protocol's "
          f"cells of the same seeds ({protocol}); written by bench/meander_candidates.py.")
    for seed in sorted({s for _, s, _, _ in cells}):
        print(f"Seed {seed} with the option: {graph_line(os.path.join(out, f'graph_seed{seed}.bin.log'))}")
        print(f"Seed {seed} without (the protocol's): {graph_line(os.path.join(protocol, f'graph_seed{seed}.bin.log'))}")
    print()
    print(f"{'cell':<22} {'method':<34} {'F without':>10} {'F with':>8} {'objective without':>18} {'objective with':>15}")
    runs = {}  # (budget, label) -> list of values
    for budget, seed, noise, cell in cells:
        name = os.path.basename(cell)
        mine, theirs = dict(cell_results(cell)), dict(cell_results(os.path.join(protocol, name)))
        for m in [MEANDER] + PLANNERS:
            if m not in mine or m not in theirs:
                continue
            a, b = theirs[m], mine[m]
            print(f"{name:<22} {m:<34} {a['fscore']:>10.2f} {b['fscore']:>8.2f} {a['objective']:>18.1f} {b['objective']:>15.1f}")
            for metric in ["fscore", "objective"]:
                runs.setdefault((budget, m, "without", metric), []).append(a[metric])
                runs.setdefault((budget, m, "with", metric), []).append(b[metric])
    for budget in sorted({b for b, _, _, _ in cells}):
        n = len([1 for b, _, _, _ in cells if b == budget])
        print()
        print(f"Budget {budget:g} m, {n} runs (mean (min-max)):")
        for metric, decimals in [("fscore", 2), ("objective", 1)]:
            meander = runs.get((budget, MEANDER, "with", metric))
            for m in PLANNERS:
                without, with_ = runs.get((budget, m, "without", metric)), runs.get((budget, m, "with", metric))
                if not without or not with_ or not meander:
                    continue
                print(f"- {metric}, {m}: without {fmt(without, decimals)}, with {fmt(with_, decimals)}; "
                      f"with the option it {compare(with_, without)} itself without, and {compare(with_, meander)} "
                      f"the small meander ({fmt(meander, decimals)})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
