#!/usr/bin/env bash
# Checks that two plan3d binaries make the same plans bit for bit (for refactors): the same map
# and graph files, and for every method the same plan.json once the planning times and the keys
# the newer binary adds (seed, options) are left out.
#   bench/same_plans.sh OLD_PLAN3D NEW_PLAN3D [OUT_DIR]
set -euo pipefail
old=$1 new=$2 out=${3:-out/same_plans}
run() {  # run BINARY DIR
  local b=$1 d=$2
  mkdir -p "$d"
  "$b" graph --scene builtin:house --candidates 3000 --out "$d/graph.bin" > "$d/graph.log" 2>&1
  "$b" map --scene builtin:house --out "$d/map.ot" > "$d/map.log" 2>&1
  for m in recursive greedy cost-benefit best-greedy greedy-tour milp circle meander hemisphere; do
    "$b" plan --scene builtin:house --map "$d/map.ot" --graph "$d/graph.bin" --budget-m 300 --method "$m" \
      --milp-time 20 --out "$d/plan_$m.json" > "$d/plan_$m.log" 2>&1
  done
  "$b" plan --scene builtin:courtyard --candidates 2000 --budget-m 400 --out "$d/plan_full_courtyard.json" \
    > "$d/plan_full.log" 2>&1
  "$b" plan --scene builtin:house --candidates 2000 --budget-s 200 --home 0,-20,12 \
    --out "$d/plan_home_time.json" > "$d/plan_home.log" 2>&1
}
run "$old" "$out/old" &
run "$new" "$out/new"
wait
python3 - "$out/old" "$out/new" <<'PY'
import filecmp, json, os, sys
a, b = sys.argv[1], sys.argv[2]
skip = {"planning_s", "options", "seed", "total_s"}
def strip(j):
    if isinstance(j, dict):
        return {k: strip(v) for k, v in j.items() if k not in skip}
    if isinstance(j, list):
        return [strip(x) for x in j]
    return j
bad = 0
for f in sorted(os.listdir(a)):
    if f.endswith(".json"):
        same = strip(json.load(open(os.path.join(a, f)))) == strip(json.load(open(os.path.join(b, f))))
    elif f.endswith((".bin", ".ot")):
        same = filecmp.cmp(os.path.join(a, f), os.path.join(b, f), shallow=False)
    else:
        continue
    print(("same      " if same else "DIFFERENT ") + f)
    bad += not same
sys.exit(1 if bad else 0)
PY
