#!/usr/bin/env bash
# Issue 18 part 5: where a plan with more objective reconstructs less. Plans SCENE at BUDGET with
# the methods given (plan3d bench: P / R / F and objective), evaluates each plan again with its
# clouds saved, and gives recall by region (bench/region_recall.py), into docs/results/regions/NAME/.
#   bench/region_compare.sh SCENE BUDGET_M METHOD[,METHOD...] [PLAN3D_BENCH_OPTION ...]
# e.g. bench/region_compare.sh builtin:canopy 300 portfolio,cost-benefit+improved
# OUT_NAME names the output folder (default: the scene's name).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scene=$1 budget=$2 methods=$3
shift 3
name=${scene##*/}; name=${name%.obj}; name=${name/builtin:/}
name=${OUT_NAME:-$name}
out=docs/results/regions/$name
clouds=$(mktemp -d)
trap 'rm -rf "$clouds"' EXIT
mkdir -p "$out"
build/bin/plan3d bench --scene "$scene" --budget-m "$budget" --methods "$methods" --budget-fractions 1 --out "$out" "$@" |
  tee "$out/bench.txt"
args=()
recalls=()
for plan in "$out"/plan_*.json; do
  label=$(basename "$plan" .json); label=${label#plan_}
  mkdir -p "$clouds/$label"
  build/bin/plan3d eval --scene "$scene" --plan "$plan" --save-clouds "$clouds/$label" --json "$clouds/$label/eval.json" >/dev/null
  recalls+=(--recall "$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['recall'])" "$clouds/$label/eval.json")")
  args+=("$label=$clouds/$label")
done
/usr/bin/python3 bench/region_recall.py --scene "$scene" "${recalls[@]}" "${args[@]}" | tee "$out/region_recall.txt"
