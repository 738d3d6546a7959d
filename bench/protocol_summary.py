#!/usr/bin/env python3
"""Issue 18's question across scenes: at each scene's protocol budgets, does recursive greedy beat,
tie or lose to the other graph methods, as published and with equal help (`+improved`)? Reads
the finished protocol folders (bench/protocol.py: each cell's results.csv, its protocol.txt) and
applies the protocol's rule (a win only where every run is above every run of the rival); the
Roberts-style MILP is a rival where a folder ran it (protocol.py --add-methods), else "not run". Totals
are per scoring rule for unknown voxels (the graphs' logs), never summed across rules.

  bench/protocol_summary.py OUT.md DIR [DIR ...]
  bench/protocol_summary.py --self-test   # made-up folders, one with the MILP added, one without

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


def summarize(folders):
    """The summary's lines for the folders given."""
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
                    if len(r["fscore"]) != len(ours["fscore"]):  # --add-methods still running
                        row.append(f"incomplete ({len(r['fscore'])} of {len(ours['fscore'])} runs)")
                        beats_both = beats_both and rival not in RIVALS[:2]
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
    return text


def self_test():
    """Made-up scenes with 2 runs per cell: on A recursive greedy is above every rival on F in
    every run (the MILP, added later, too), on B it overlaps cost-benefit and has no MILP, D is A
    with the MILP added to one run only (incomplete, not counted); C has no protocol.txt."""
    import tempfile
    head = "method," + ",".join(protocol.METRICS) + "\n"

    def row(method, f, objective):
        values = {"fscore": f, "objective": objective}
        return method + "," + ",".join(str(values.get(m, 50.0)) for m in protocol.METRICS) + "\n"

    with tempfile.TemporaryDirectory() as root:
        for scene, cost_benefit_f, milp in [("A", (80.0, 81.0), True), ("B", (89.0, 95.0), False),
                                            ("D", (80.0, 81.0), "first cell only")]:
            folder = os.path.join(root, scene)
            os.makedirs(folder)
            open(os.path.join(folder, "protocol.txt"), "w").write(
                f"Scene `{scene}.obj`, unknown-voxel rule crease (2 runs)\n")
            for noise, i in [(1, 0), (2, 1)]:
                cell = os.path.join(folder, f"seed1_noise{noise}_100m")
                os.makedirs(os.path.join(cell, protocol.ADDED))
                rows = [row("recursive greedy (ours)", 90.0 + i, 1000), row("next best view", 70.0 + i, 900),
                        row("cost-benefit", cost_benefit_f[i], 1000), row("greedy tour (prototype)", 60.0, 800)]
                rows += [row("recursive greedy (ours) +improved", 91.0, 1100),
                         row("next best view +improved", 92.0, 1000), row("cost-benefit +improved", 79.0, 1200),
                         row("greedy tour (prototype) +improved", 90.0 + i, 1100)]
                open(os.path.join(cell, "results.csv"), "w").write(head + "".join(rows))
                if milp is True or (milp and noise == 1):
                    open(os.path.join(cell, protocol.ADDED, "results.csv"), "w").write(
                        head + row(MILP, 85.0, 1000) + row(MILP + " +improved", 95.0, 1300))
        text = "\n".join(summarize([os.path.join(root, s) for s in ["A", "B", "C", "D"]]))
    table = [line for line in text.splitlines() if line.startswith(("| A", "| B", "| D"))]
    # Per rival (next best view, cost-benefit, greedy tour, MILP; then the same +improved): F / objective.
    expect_a = ["win / win", "win / tie", "win / win", "win / tie", "loss / win", "win / loss", "tie / tie",
                "loss / loss"]
    expect_b = ["win / win", "tie / tie", "win / win", "not run", "loss / win", "win / loss", "tie / tie", "not run"]
    expect_d = expect_a[:3] + ["incomplete (1 of 2 runs)"] + expect_a[4:7] + ["incomplete (1 of 2 runs)"]
    assert len(table) == 3, text
    for line, expect in zip(table, [expect_a, expect_b, expect_d]):
        got = [c.strip() for c in line.strip("|").split("|")[2:]]
        assert got == expect, (line, expect)
    for want in ["the paper's claim (recursive greedy above next best view and cost-benefit on the F-score) "
                 "holds in 2 of 3 cells", "recursive greedy +improved above next best view +improved and "
                 "cost-benefit +improved on the F-score) holds in 0 of 3 cells",
                 "recursive greedy vs MILP, F-score: wins 1, ties 0, losses 0",
                 "recursive greedy +improved vs MILP +improved, F-score: wins 0, ties 0, losses 1",
                 "recursive greedy vs cost-benefit, F-score: wins 2, ties 1, losses 0", "Not finished, not read:",
                 "from 3 finished protocol folders"]:
        assert want in text, (want, text)
    print("protocol_summary: self-test passed")


def main():
    if sys.argv[1:] == ["--self-test"]:
        return self_test()
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    out, folders = sys.argv[1], sys.argv[2:]
    text = summarize(folders)
    with open(out + ".tmp", "w") as f:
        f.write("\n".join(text) + "\n")
    os.replace(out + ".tmp", out)
    print("\n".join(text))


if __name__ == "__main__":
    main()
