#!/usr/bin/env bash
# The live loop over DDS, measured (issue 15): on a built-in scene, with no service given the
# mesh, `plan3d up --site`, the simulated drone's initial flight, then either one live plan of
# budget B, or two iterations of B/2 (plan, fly, re-plan from the drone's position with the
# flown views, fly). Every image flown is evaluated against the true mesh (plan3d eval of the
# plans' captures with the initial scan). Writes docs/results/loop/SCENE.{md,json}.
#   bench/live_loop.sh [SCENE [BUDGET_M]]      (default builtin:house 300)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scene=${1:-builtin:house} budget=${2:-300}
name=${scene#builtin:}
site=deploy/sites/builtin_$name.json
out=out/live_loop/$name results=docs/results/loop
mkdir -p "$out" "$results"
export CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml
export ROS_DOMAIN_ID=${ROS_DOMAIN_ID:-77}
plan3d=build/bin/plan3d
half=$(python3 -c "print($budget / 2)")
now() { date +%s.%N; }

run_variant() {  # run_variant NAME BUDGET ITERATIONS
  local v=$1 b=$2 n=$3 d=$out/$1
  mkdir -p "$d"
  $plan3d up --site "$site" > "$d/up.log" 2>&1 &
  local up=$!
  $plan3d fly --scene "$scene" --pattern auto --rate-hz 0 --wait-integrated 600 > "$d/fly0.log" 2>&1
  local flown=() plans=()
  for i in $(seq 1 "$n"); do
    local t0; t0=$(now)
    $plan3d call plan --map live --budget "$b" "${flown[@]}" --out "$d/plan$i.json" --timeout 1200 > "$d/call$i.log" 2>&1
    python3 -c "print(round($(now) - $t0, 2))" >> "$d/reply_s.txt"
    $plan3d fly --scene "$scene" --plan "$d/plan$i.json" --rate-hz 0 --wait-integrated 600 > "$d/fly$i.log" 2>&1
    flown+=(--flown "$d/plan$i.json")
    plans+=(--plan "$d/plan$i.json")
  done
  kill "$up"; wait "$up" || true
  $plan3d eval --scene "$scene" "${plans[@]}" --with-initial --json "$d/eval.json" > "$d/eval.log" 2>&1
}

run_variant one_plan "$budget" 1
run_variant two_halves "$half" 2
python3 - "$out" "$results/$name" "$scene" "$budget" <<'PY'
import json, sys
out, base, scene, budget = sys.argv[1:5]
rows = []
for v, label in (("one_plan", f"one live plan of {budget} m"), ("two_halves", f"two iterations of {float(budget)/2:g} m")):
    e = json.load(open(f"{out}/{v}/eval.json"))
    plans = [json.load(open(f"{out}/{v}/plan{i}.json")) for i in (1, 2) if v == "two_halves" or i == 1]
    times = [float(t) for t in open(f"{out}/{v}/reply_s.txt").read().split()]
    rows.append({"variant": label, "captures": sum(p["captures"] for p in plans),
                 "length_m": round(sum(p["length_m"] for p in plans), 1),
                 "objective": round(sum(p["objective"] for p in plans), 1),
                 "precision": round(e["precision"], 2), "recall": round(e["recall"], 2), "fscore": round(e["fscore"], 2),
                 "plan_objectives": [round(p["objective"], 1) for p in plans],
                 "graph_sources": [p["map"]["graph_source"] for p in plans],
                 "map_scans": [p["map"]["scans"] for p in plans],
                 "reply_s": times})
json.dump(rows, open(base + ".json", "w"), indent=1)
md = f"Scene `{scene}`, live loop over DDS (no service given the mesh), budget {budget} m in all.\n\n"
md += "| variant | captures | length (m) | objective per plan (sum) | precision | recall | F-score | request to reply (s) | graph |\n|---|---|---|---|---|---|---|---|---|\n"
for r in rows:
    per = " + ".join(str(o) for o in r["plan_objectives"])
    md += (f"| {r['variant']} | {r['captures']} | {r['length_m']} | {per} ({r['objective']}) | {r['precision']} | "
           f"{r['recall']} | {r['fscore']} | {', '.join(str(t) for t in r['reply_s'])} | {'; '.join(r['graph_sources'])} |\n")
open(base + ".md", "w").write(md)
print(md)
PY
