#!/usr/bin/env python3
"""Whether CBC proved the Roberts-style MILP's tours optimal in the protocol's cells: per scene
folder, the plans' status (plan.json `status`: complete = proven, timeout = the time limit's
incumbent) and planning time, from each cell's added/ folder (bench/protocol.py --add-methods).

  bench/milp_status.py OUT.txt DIR [DIR ...]
  bench/milp_status.py --self-test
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


def status_lines(folders):
    lines = ["The Roberts-style MILP's plans in the protocol's cells (written by bench/milp_status.py): "
             "per scene and budget, how many of the cells' plans CBC proved optimal, and their planning times."]
    for folder in folders:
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
    return lines


def self_test():
    """Made-up cells: a proven plan and a time-limit one count per budget; a cell that only
    evaluated another cell's plan is not counted twice; a folder without MILP rows says so."""
    import tempfile
    with tempfile.TemporaryDirectory() as root:
        scene, empty = os.path.join(root, "scene"), os.path.join(root, "other")
        os.makedirs(empty)
        for cell, status, seconds, log in [("seed1_noise1_100m", "complete", 0.4, "wrote (70 s)"),
                                           ("seed1_noise2_100m", "complete", 0.4, "planned in the run writing x"),
                                           ("seed2_noise1_100m", "timeout", 60.3, "wrote (90 s)")]:
            added = os.path.join(scene, cell, "added")
            os.makedirs(added)
            with open(os.path.join(added, PLAN), "w") as f:
                json.dump({"status": status, "planning_s": seconds}, f)
            with open(os.path.join(added, "bench.txt"), "w") as f:
                f.write(log + "\n")
        lines = status_lines([scene, empty])
    expect = ["- scene, 100 m: 1 of 2 plans proven optimal, planned in 0.4 to 60.3 s", "- other: no MILP rows (not run)"]
    assert lines[1:] == expect, lines
    print("milp_status: self-test passed")


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    lines = status_lines(sys.argv[2:])
    with open(sys.argv[1] + ".tmp", "w") as f:
        f.write("\n".join(lines) + "\n")
    os.replace(sys.argv[1] + ".tmp", sys.argv[1])
    print("\n".join(lines))


if __name__ == "__main__":
    main()
