#!/usr/bin/env bash
# Issue 18 part 5: recall by region of bench/live_loop.sh's flights (every image flown, the
# initial scan included, as the loop's own evaluation): does the second flight of "two
# iterations of B/2" reach what lies under a roof? Reads out/live_loop/NAME/seed*/{one_plan,
# two_halves}; writes docs/results/loop/NAME_regions.txt.
#   bench/loop_regions.sh SCENE          (builtin:canopy or builtin:porch: the scenes with named regions)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
scene=$1
name=${scene#builtin:}
out=out/live_loop/$name
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
args=() recalls=()
for d in "$out"/seed*/one_plan "$out"/seed*/two_halves; do
  [ -f "$d/eval.json" ] || { echo "loop_regions: $d has no eval.json (run bench/live_loop.sh $scene first)" >&2; exit 1; }
  seed=$(basename "$(dirname "$d")") variant=$(basename "$d")
  label=${seed}_$variant
  plans=()
  for p in "$d"/plan*.json; do plans+=(--plan "$p"); done
  mkdir -p "$work/$label"
  # As live_loop.sh evaluates: all the flights' captures with the initial scan.
  build/bin/plan3d eval --scene "$scene" "${plans[@]}" --with-initial --save-clouds "$work/$label" \
    --json "$work/$label/eval.json" > /dev/null
  recalls+=(--recall "$(/usr/bin/python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['recall'])" "$work/$label/eval.json")")
  args+=("$label=$work/$label")
done
mkdir -p docs/results/loop
/usr/bin/python3 bench/region_recall.py --scene "$scene" "${recalls[@]}" "${args[@]}" | tee "docs/results/loop/${name}_regions.txt"
