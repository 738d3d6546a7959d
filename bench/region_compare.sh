#!/usr/bin/env bash
# Issue 18 part 5: where a plan with more objective reconstructs less. Builds SCENE's graph, plans
# it at BUDGET with the methods given (plan3d bench: P / R / F and objective), evaluates each plan
# again with its clouds saved and gives recall by region (bench/region_recall.py), and, per box of
# COUNT_BOXES, each plan's objective from the voxels the map observed and from unknown ones
# (bench_planner --parts voxels --plan), into docs/results/regions/NAME/.
#   bench/region_compare.sh SCENE BUDGET_M METHOD[,METHOD...] [PLAN3D_BENCH_OPTION ...]
# e.g. bench/region_compare.sh builtin:canopy 300 portfolio,cost-benefit+improved
# OUT_NAME names the output folder (default: the scene's name); GRAPH_ARGS are options of
# `plan3d graph` (e.g. "--discount 2"); COUNT_BOXES="x0,y0,z0,x1,y1,z1 ..." (default: none).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scene=$1 budget=$2 methods=$3
shift 3
name=${scene##*/}; name=${name%.obj}; name=${name/builtin:/}
name=${OUT_NAME:-$name}
out=docs/results/regions/$name
bin=${BIN:-build/bin}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
# The graph once, so that the bench and the objective's breakdown see the same one.
# shellcheck disable=SC2086
"$bin"/plan3d graph --scene "$scene" ${GRAPH_ARGS:-} --out "$work/graph.bin" > "$work/graph.log"
"$bin"/plan3d bench --scene "$scene" --graph "$work/graph.bin" --budget-m "$budget" --methods "$methods" \
  --budget-fractions 1 --out "$out" "$@" | tee "$out/bench.txt"
args=()
recalls=()
plans=()
for plan in "$out"/plan_*.json; do
  label=$(basename "$plan" .json); label=${label#plan_}
  mkdir -p "$work/$label"
  "$bin"/plan3d eval --scene "$scene" --plan "$plan" --save-clouds "$work/$label" --json "$work/$label/eval.json" >/dev/null
  recalls+=(--recall "$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['recall'])" "$work/$label/eval.json")")
  args+=("$label=$work/$label")
  plans+=(--plan "$plan")
done
/usr/bin/python3 bench/region_recall.py --scene "$scene" "${recalls[@]}" "${args[@]}" | tee "$out/region_recall.txt"
if [ -n "${COUNT_BOXES:-}" ]; then
  boxes=()
  for b in $COUNT_BOXES; do boxes+=(--count-box "$b"); done
  { echo "# bench_planner --scene $scene --graph GRAPH --parts voxels ${boxes[*]} ${plans[*]}"
    "$bin"/bench_planner --scene "$scene" --graph "$work/graph.bin" --parts voxels "${boxes[@]}" "${plans[@]}"; } |
    tee "$out/objective_by_box.txt"
fi
