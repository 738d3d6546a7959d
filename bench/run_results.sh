#!/usr/bin/env bash
# Reproduces docs/PLANNER.md (objective vs budget) and docs/RESULTS.md (planned + evaluated) for
# the built-in scenes and those in ../shared/scenes. Needs a Release build (./tools/test or
# ./tools/demo builds one). Takes hours on 2 cores; each part can run alone:
#   bench/run_results.sh planner   # objective vs budget, every scene
#   bench/run_results.sh eval      # plan3d bench (P / R / F), every scene
#   bench/run_results.sh dds       # plan request round trips, plain and with DDS Security (docs/DDS.md)
#   bench/run_results.sh gap       # optimality gap per instance (bench_gap), docs/results/gap
#   bench/run_results.sh speed     # the portfolio's planning time, side by side (bench_planner)
#   bench/run_results.sh integration  # map integration vs OctoMap's insertPointCloud (bench_integration)
#   bench/run_results.sh scoring   # scorer vs raw Embree vs OctoMap castRay (bench_scoring, largest shared scene)
#   bench/run_results.sh evaltime  # plan3d eval of a 150-capture plan per shared scene, its phase times (docs/results/eval_time)
# NOTE (issue 18): the evaluation protocol of the issue (budgets at ~40% / 75% of saturation, mean
# and min-max over 3 candidate seeds x 2 depth-noise seeds, bold only outside the spread) is
# bench/protocol.py SCENE OUT_DIR, one scene at a time (docs/results/protocol/NAME, summed up by
# bench/protocol_summary.py); `eval` below still runs one seed at one budget per scene
# (docs/RESULTS.md's single-run tables).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
shared=${PLAN3D_SHARED_DIR:-../shared}
scenes=(builtin:house builtin:courtyard builtin:street)
for f in "$shared"/scenes/*.obj; do [ -f "$f" ] && scenes+=("$f"); done
name() { local n=${1##*/}; n=${n%.obj}; echo "${n/builtin:/}"; }
what=${1:-all}
if [ "$what" = planner ] || [ "$what" = all ]; then
  for s in "${scenes[@]}"; do
    # docs/PLANNER.md's tables were measured with the paper's objective (Eq. 4), before issue 18
    # (their "recursive" is today's portfolio). Every graph method as published and +improved
    # (equal help), and the portfolio:
    build/bin/bench_planner --scene "$s" --budgets 300,600,900,1500,3000 --objective paper \
      --methods portfolio,recursive,recursive+improved,greedy,greedy+improved,cost-benefit,cost-benefit+improved,greedy-tour,greedy-tour+improved \
      --out docs/results/planner | tee "docs/results/planner/$(name "$s").txt"
  done
fi
if [ "$what" = eval ] || [ "$what" = all ]; then
  for s in "${scenes[@]}"; do
    # The house is small: at 900 m every method covers it; 300 m separates them.
    budget=900; [ "$s" = builtin:house ] && budget=300
    build/bin/plan3d bench --scene "$s" --budget-m "$budget" --milp-time 120 --chart-milp-time 10 --out "docs/results/bench/$(name "$s")" |
      tee "docs/results/bench/$(name "$s").txt"
  done
fi
if [ "$what" = dds ] || [ "$what" = all ]; then
  # Round trips only (the occupancy-update part needs the shared Munich scene and takes minutes).
  mkdir -p docs/results/dds
  CYCLONEDDS_URI=file://$PWD/deploy/cyclonedds/loopback.xml build/bin/bench_dds --parts roundtrip --plans 10 |
    tee docs/results/dds/roundtrip.txt
fi
if [ "$what" = gap ] || [ "$what" = all ]; then
  build/bin/bench_gap --sizes 15,20,25 --instances 2 --time-limit 60 --out docs/results/gap | tee docs/results/gap/gap.txt
fi
if [ "$what" = speed ] || [ "$what" = all ]; then
  # The portfolio's planning time (10,000 candidates) side by side in one run: seeds sequential vs
  # parallel, local search incremental vs from scratch; at 900 m and at 3000 m. SPEED_GRAPH: a
  # graph file of builtin:courtyard (plan3d graph --scene builtin:courtyard) instead of building
  # it again (15 min).
  mkdir -p docs/results/planner/portfolio_speed
  for budget in 900 3000; do
    out=docs/results/planner/portfolio_speed/courtyard.txt
    [ "$budget" = 900 ] || out=docs/results/planner/portfolio_speed/courtyard_$budget.txt
    build/bin/bench_planner --scene builtin:courtyard ${SPEED_GRAPH:+--graph "$SPEED_GRAPH"} --parts portfolio \
      --speed-budget "$budget" --out docs/results/planner/portfolio_speed | tee "$out"
  done
fi
if [ "$what" = integration ] || [ "$what" = all ]; then
  # Alone on the cores: OctoMap's insertPointCloud runs on one thread, ours on both.
  mkdir -p docs/results/bench_integration
  build/bin/bench_integration | tee docs/results/bench_integration/house.txt
fi
if [ "$what" = scoring ] || [ "$what" = all ]; then
  mkdir -p docs/results/bench_scoring
  build/bin/bench_scoring | tee docs/results/bench_scoring/largest_shared_scene.txt
fi
if [ "$what" = evaltime ] || [ "$what" = all ]; then
  # Alone on the cores. The plan: the first 150 captures of the scene's greedy-tour plan from `eval`.
  mkdir -p docs/results/eval_time
  for s in "${scenes[@]}"; do
    [ "${s#builtin:}" = "$s" ] || continue  # the shared scenes
    n=$(name "$s")
    src=docs/results/bench/$n/plan_greedy_tour__prototype_.json
    [ -f "$src" ] || { echo "evaltime: $src missing (run eval first), skipped"; continue; }
    python3 bench/plan_captures.py first 150 "$src" "docs/results/eval_time/$n.plan.json"
    build/bin/plan3d eval --scene "$s" --plan "docs/results/eval_time/$n.plan.json" \
      --json "docs/results/eval_time/$n.eval.json" | tee "docs/results/eval_time/$n.txt"
  done
  /usr/bin/python3 - docs/results/eval_time/*.eval.json > docs/results/eval_time/summary.md <<'PY'
import json, os, sys
print("| scene | ground-truth samples | eval total (s) | fusion (s) | ground truth (s) | scoring (s) |")
print("|---|---|---|---|---|---|")
for path in sys.argv[1:]:
    j = json.load(open(path))
    t = j["timings_s"]
    print(f"| {os.path.basename(path)[:-len('.eval.json')]} | {j['points']['ground_truth_samples'] / 1e6:.0f} M | {t['total']:.1f} | "
          f"{t['fusion']:.1f} | {t['ground_truth']:.1f} | {t['scoring']:.1f} |")
PY
  cat docs/results/eval_time/summary.md
fi
