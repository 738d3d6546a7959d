#!/usr/bin/env python3
"""Whether CBC proved the Roberts-style MILP's tours optimal in the protocol's cells: per scene
folder, the plans' status (plan.json `status`: complete = proven, timeout = the time limit's
incumbent) and planning time, from each cell's added/ folder (bench/protocol.py --add-methods).

  bench/milp_status.py OUT.txt DIR [DIR ...]
"""
import json
import os
import re
import sys

PLAN = "plan_roberts_et_al__style_milp.json"


def scene_status(folder):
    """(seed, noise, budget, status, planning_s) of each MILP plan made: a cell whose bench only
    evaluated another cell's plans (`planned in the run writing`, --more-noise-seeds) is left out."""
    out = []
    for name in sorted(os.listdir(folder)):
        m = re.fullmatch(r"seed(\d+)_noise(\d+)_([0-9.]+)m", name)
        path = os.path.join(folder, name, "added", PLAN)
        log = os.path.join(folder, name, "added", "bench.txt")
        if m and os.path.exists(log) and "planned in the run writing" in open(log).read():
            continue
        if m and os.path.exists(path):
            with open(path) as f:
                plan = json.load(f)
            out.append((int(m.group(1)), int(m.group(2)), float(m.group(3)), plan["status"], plan["planning_s"]))
    return out


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    lines = ["The Roberts-style MILP's plans in the protocol's cells (written by bench/milp_status.py): "
             "per scene and budget, how many of the cells' plans CBC proved optimal, and their planning times."]
    for folder in sys.argv[2:]:
        cells = scene_status(folder)
        if not cells:
            lines.append(f"- {os.path.basename(folder)}: no MILP rows (not run)")
            continue
        for budget in sorted({c[2] for c in cells}):
            at = [c for c in cells if c[2] == budget]
            proven = sum(1 for c in at if c[3] == "complete")
            times = [c[4] for c in at]
            lines.append(f"- {os.path.basename(folder)}, {budget:g} m: {proven} of {len(at)} plans proven optimal, "
                         f"planned in {min(times):.1f} to {max(times):.1f} s")
    with open(sys.argv[1] + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(sys.argv[1] + ".tmp", sys.argv[1])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
