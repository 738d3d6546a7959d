#!/bin/bash
# The graph option meander_candidates (pipeline/graph_build.hpp) against the default, on one
# protocol scene: the same candidate seed's graph with the small meander's views added, benched
# at the protocol's budgets and depth-noise seeds, then compared with the protocol's own cells of
# that seed (bench/meander_candidates.py writes OUT_DIR/summary.txt).
#
#   bench/meander_candidates.sh SCENE PROTOCOL_DIR OUT_DIR SEED BUDGET_M [BUDGET_M ...]
#
# e.g. bench/meander_candidates.sh ../shared/scenes/cj_delfshaven_block150.obj \
#        docs/results/protocol/cj_delfshaven_block150 docs/results/meander_candidates/cj_delfshaven_block150 1 2590 750
# Needs a Release build (build/bin). The graph (about 100 MB) is kept in OUT_DIR but not committed.
set -euo pipefail
[ $# -ge 5 ] || { sed -n 2,11p "$0"; exit 2; }
cd "$(dirname "$0")/.."
scene=$1 protocol=$2 out=$3 seed=$4
shift 4
mkdir -p "$out"
graph=$out/graph_seed$seed.bin
if [ ! -f "$graph" ]; then
  build/bin/plan3d graph --scene "$scene" --seed "$seed" --meander-candidates --out "$graph" > "$graph.log.tmp" 2>&1
  mv "$graph.log.tmp" "$graph.log"
fi
for budget in "$@"; do
  for noise in 1 2; do
    cell=$out/seed${seed}_noise${noise}_${budget}m
    [ -f "$cell/results.csv" ] && continue
    mkdir -p "$cell"
    build/bin/plan3d bench --scene "$scene" --graph "$graph" --seed "$seed" --noise-seed "$noise" --budget-m "$budget" \
      --methods meander,portfolio,recursive+improved,cost-benefit+improved --chart-milp-time 1 --budget-fractions 1 \
      --out "$cell" > "$cell/bench.txt.tmp" 2>&1
    mv "$cell/bench.txt.tmp" "$cell/bench.txt"
  done
done
python3 bench/meander_candidates.py "$protocol" "$out" > "$out/summary.txt.tmp"
mv "$out/summary.txt.tmp" "$out/summary.txt"
cat "$out/summary.txt"
