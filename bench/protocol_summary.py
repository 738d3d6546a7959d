#!/usr/bin/env python3
"""Issue 18's question across scenes: at each scene's protocol budgets, does recursive greedy beat,
tie or lose to the other graph methods, as published and with equal help (`+improved`)? Reads
the finished protocol folders (bench/protocol.py: each cell's results.csv, its protocol.txt) and
applies the protocol's rule (a win only where every run is above every run of the rival); the
Roberts-style MILP is a rival where a folder ran it (protocol.py --add-methods), else "not run". Totals
are per scoring rule for unknown voxels (the graphs' logs), never summed across rules.

  bench/protocol_summary.py OUT.md DIR [DIR ...]

A folder whose protocol.txt is missing (a run not finished) is listed as not done, not read.
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import protocol  # noqa: E402

MILP = "Roberts et al. style MILP"  # only in folders that ran it (protocol.py --add-methods)
RIVALS = ["next best view", "cost-benefit", "greedy tour (prototype)", MILP]
SHORT = {"next best view": "next best view", "cost-benefit": "cost-benefit", "greedy tour (prototype)": "greedy tour",
         MILP: "MILP"}
WORD = {"beats": "win", "ties": "tie", "loses to": "loss"}


def read_rows(folder):
    """(budgets, rows) of a protocol folder, rows as bench/protocol.py's bench_runs gives them."""
    rows, budgets = [], set()
    for name in sorted(os.listdir(folder)):
        m = re.fullmatch(r"seed(\d+)_noise(\d+)_([0-9.]+)m", name)
        if not m:
            continue
        path = os.path.join(folder, name, "results.csv")
        if not os.path.exists(path):
            sys.exit(f"protocol_summary: {path} is missing, yet {folder}/protocol.txt exists")
        budget = float(m.group(3))
        budgets.add(budget)
        rows += [(int(m.group(1)), int(m.group(2)), budget, method, values)
                 for method, values in protocol.cell_results(os.path.join(folder, name))]
    return sorted(budgets), rows


def scene_of(folder):
    text = open(os.path.join(folder, "protocol.txt")).read()
    m = re.search(r"Scene `([^`]+)`", text)
    rule = re.search(r"unknown-voxel rule (\w+)", text)
    runs = re.search(r"\((\d+) runs\)", text)
    scene = m.group(1) if m else folder
    if scene.endswith((".obj", ".ply", ".gltf", ".glb")):  # a shared scene's file: its name
        scene = os.path.splitext(os.path.basename(scene))[0]
    return scene, rule.group(1) if rule else "occupied", runs.group(1) if runs else "?"


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, folders = sys.argv[1], sys.argv[2:]
    head = ["scene (scoring, runs per cell)", "budget (m)"]
    for suffix in ["", " +improved"]:
        for rival in RIVALS:
            head.append(f"recursive{suffix} vs {SHORT[rival]}{suffix}: F / objective")
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    counts = {}  # (rule, suffix, rival, metric) -> {word: n}: totals per scoring rule, never mixed
    claim = {}  # (rule, suffix) -> [cells where recursive beats both NBV and cost-benefit on F, cells]
    not_done = []
    for folder in folders:
        if not os.path.exists(os.path.join(folder, "protocol.txt")):
            not_done.append(folder)
            continue
        scene, rule, runs = scene_of(folder)
        budgets, rows = read_rows(folder)
        for budget in budgets:
            cells = protocol.cells_at(rows, budget)
            row = [f"{scene} ({rule}, {runs})", f"{budget:g}"]
            for suffix in ["", " +improved"]:
                ours = cells["recursive greedy (ours)" + suffix]
                beats_both = True
                for rival in RIVALS:
                    r = cells.get(rival + suffix)
                    if r is None and rival == MILP:
                        row.append("not run")
                        continue
                    words = []
                    for metric in ["fscore", "objective"]:
                        w = protocol.compare(ours[metric], r[metric])
                        counts.setdefault((rule, suffix, rival, metric), {}).setdefault(w, 0)
                        counts[(rule, suffix, rival, metric)][w] += 1
                        words.append(WORD[w])
                        if metric == "fscore" and rival in RIVALS[:2] and w != "beats":
                            beats_both = False
                    row.append(" / ".join(words))
                c = claim.setdefault((rule, suffix), [0, 0])
                c[0] += beats_both
                c[1] += 1
            lines.append("| " + " | ".join(row) + " |")
    text = [f"Written by `bench/protocol_summary.py` from {len(folders) - len(not_done)} finished protocol "
            f"folders. Each entry: recursive greedy against the rival on the F-score / on the objective "
            f"at that budget; win or loss only where every run of one is above every run of the other, "
            f"else tie (bench/protocol.py's rule).", ""] + lines + [""]
    for (rule, suffix), (done, total) in sorted(claim.items()):
        text.append(f"- Scoring {rule}: the paper's claim (recursive greedy{suffix} above next best view{suffix} "
                    f"and cost-benefit{suffix} on the F-score) holds in {done} of {total} cells.")
    for (rule, suffix, rival, metric), c in sorted(counts.items()):
        name = "F-score" if metric == "fscore" else "objective"
        text.append(f"- Scoring {rule}: recursive greedy{suffix} vs {SHORT[rival]}{suffix}, {name}: "
                    f"wins {c.get('beats', 0)}, ties {c.get('ties', 0)}, losses {c.get('loses to', 0)}")
    if not_done:
        text.append(f"- Not finished, not read: {', '.join(not_done)}.")
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(text) + "\n")
    os.replace(out + ".tmp", out)
    print("\n".join(text))


if __name__ == "__main__":
    main()
