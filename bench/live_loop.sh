#!/usr/bin/env bash
# The live loop over DDS, measured (issue 15): on a built-in scene, with no service given the
# mesh, `plan3d up --site`, the simulated drone's initial flight, then either one live plan of
# budget B, or two iterations of B/2 (plan, fly, re-plan from the drone's position with the
# flown views, fly). Every image flown is evaluated against the true mesh (plan3d eval of the
# plans' captures with the initial scan). Each seed (the graph's: candidates, orientations,
# RRT*) runs both variants; the table gives every seed's row and each variant's spread.
# Writes docs/results/loop/SCENE.{md,json}.
#   bench/live_loop.sh [SCENE [BUDGET_M]]      (default builtin:house 300; SEEDS="1 2 3")
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scene=${1:-builtin:house} budget=${2:-300}
seeds=${SEEDS:-1 2 3}
name=${scene#builtin:}
site=deploy/sites/builtin_$name.json
out=out/live_loop/$name results=docs/results/loop
mkdir -p "$out" "$results"
export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-77}
# A copy of the binary: a rebuild while this runs must not change what is measured.
plan3d=$out/plan3d
[ "${REPORT_ONLY:-0}" = 1 ] || cp build/bin/plan3d "$plan3d"
half=$(python3 -c "print($budget / 2)")
now() { date +%s.%N; }

run_variant() {  # run_variant DIR BUDGET ITERATIONS SEED
  local d=$1 b=$2 n=$3 seed=$4
  rm -rf "$d"
  mkdir -p "$d"
  $plan3d up --site "$site" --seed "$seed" > "$d/up.log" 2>&1 &
  local up=$!
  $plan3d fly --scene "$scene" --pattern auto --rate-hz 0 --wait-integrated 600 > "$d/fly0.log" 2>&1
  local flown=() plans=()
  for i in $(seq 1 "$n"); do
    local t0; t0=$(now)
    $plan3d call plan --map live --budget "$b" --seed "$seed" "${flown[@]}" --out "$d/plan$i.json" --timeout 1200 \
      > "$d/call$i.log" 2>&1
    python3 -c "print(round($(now) - $t0, 2))" >> "$d/reply_s.txt"
    $plan3d fly --scene "$scene" --plan "$d/plan$i.json" --rate-hz 0 --wait-integrated 600 > "$d/fly$i.log" 2>&1
    flown+=(--flown "$d/plan$i.json")
    plans+=(--plan "$d/plan$i.json")
  done
  kill "$up"; wait "$up" || true
  $plan3d eval --scene "$scene" "${plans[@]}" --with-initial --json "$d/eval.json" > "$d/eval.log" 2>&1
}

# REPORT_ONLY=1: the tables again from the runs in out/ (nothing is run).
if [ "${REPORT_ONLY:-0}" != 1 ]; then
  for seed in $seeds; do
    run_variant "$out/seed$seed/one_plan" "$budget" 1 "$seed"
    run_variant "$out/seed$seed/two_halves" "$half" 2 "$seed"
  done
fi
python3 - "$out" "$results/$name" "$scene" "$budget" $seeds <<'PY'
import json, sys
out, base, scene, budget = sys.argv[1:5]
seeds = [int(s) for s in sys.argv[5:]]
labels = (("one_plan", f"one live plan of {budget} m"), ("two_halves", f"two iterations of {float(budget)/2:g} m"))
rows = []
for seed in seeds:
    for v, label in labels:
        d = f"{out}/seed{seed}/{v}"
        e = json.load(open(f"{d}/eval.json"))
        plans = [json.load(open(f"{d}/plan{i}.json")) for i in ((1, 2) if v == "two_halves" else (1,))]
        times = [float(t) for t in open(f"{d}/reply_s.txt").read().split()]
        rows.append({"variant": label, "seed": seed, "captures": sum(p["captures"] for p in plans),
                     "length_m": round(sum(p["length_m"] for p in plans), 1),
                     "objective": round(sum(p["objective"] for p in plans), 1),
                     "precision": round(e["precision"], 2), "recall": round(e["recall"], 2),
                     "fscore": round(e["fscore"], 2),
                     "plan_objectives": [round(p["objective"], 1) for p in plans],
                     "graph_sources": [p["map"]["graph_source"] for p in plans],
                     "map_scans": [p["map"]["scans"] for p in plans],
                     "reply_s": times})
summary = []
for _, label in labels:
    rs = [r for r in rows if r["variant"] == label]
    def span(key):
        vals = [r[key] for r in rs]
        return {"mean": round(sum(vals) / len(vals), 2), "min": min(vals), "max": max(vals)}
    summary.append({"variant": label, "seeds": len(rs), "fscore": span("fscore"), "recall": span("recall"),
                    "objective": span("objective"), "reply_s": {"mean": round(sum(sum(r["reply_s"]) for r in rs) / len(rs), 2),
                                                                 "min": round(min(sum(r["reply_s"]) for r in rs), 2),
                                                                 "max": round(max(sum(r["reply_s"]) for r in rs), 2)}})
a, b = summary
def verdict(key, what):
    if len(seeds) < 2:
        return f"{what}: no verdict (one seed: no spread to compare with)"
    if a[key]["min"] > b[key]["max"]:
        return f"{what}: {a['variant']} wins (its lowest over the seeds is above the other's highest)"
    if b[key]["min"] > a[key]["max"]:
        return f"{what}: {b['variant']} wins (its lowest over the seeds is above the other's highest)"
    return f"{what}: no win (the ranges over the seeds overlap)"
verdicts = [verdict("fscore", "F-score"), verdict("objective", "objective (sum)")]
json.dump({"scene": scene, "budget_m": float(budget), "seeds": seeds, "rows": rows, "summary": summary,
           "verdicts": verdicts}, open(base + ".json", "w"), indent=1)
md = f"Scene `{scene}`, live loop over DDS (no service given the mesh), budget {budget} m in all, seeds {seeds}.\n\n"
md += "| variant | seed | captures | length (m) | objective per plan (sum) | precision | recall | F-score | request to reply (s) | scans planned on | graph |\n"
md += "|---|---|---|---|---|---|---|---|---|---|---|\n"
for r in rows:
    per = " + ".join(str(o) for o in r["plan_objectives"])
    md += (f"| {r['variant']} | {r['seed']} | {r['captures']} | {r['length_m']} | {per} ({r['objective']}) | {r['precision']} | "
           f"{r['recall']} | {r['fscore']} | {', '.join(str(t) for t in r['reply_s'])} | "
           f"{', '.join(str(s) for s in r['map_scans'])} | {'; '.join(r['graph_sources'])} |\n")
md += "\n| variant | seeds | F-score mean [min, max] | recall mean [min, max] | objective (sum) mean [min, max] | request to reply, all plans (s) mean [min, max] |\n|---|---|---|---|---|---|\n"
for s in summary:
    f = lambda k: f"{s[k]['mean']} [{s[k]['min']}, {s[k]['max']}]"
    md += f"| {s['variant']} | {s['seeds']} | {f('fscore')} | {f('recall')} | {f('objective')} | {f('reply_s')} |\n"
md += "\n" + "\n".join(f"- {v}" for v in verdicts) + "\n"
open(base + ".md", "w").write(md)
print(md)
PY
