#!/bin/bash
# The evaluation's peak memory and time, two plan3d builds side by side on the same plans (one
# after the other, in one run): e.g. before and after a change to the fusion. Each row also gives
# the scores and the fused point count, which must be the same for both builds.
#
#   bench/eval_memory.sh OLD_PLAN3D NEW_PLAN3D SCENE OUT.txt PLAN.json [PLAN.json ...]
#
# Needs GNU time (/usr/bin/time, Debian package `time`). Run it alone on the machine: peak
# memory is what it is for.
set -euo pipefail
[ $# -ge 5 ] || { sed -n 2,8p "$0"; exit 2; }
old=$1 new=$2 scene=$3 out=$4
shift 4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
{
  echo "evaluation peak memory: $scene, noise seed 1; old = $old, new = $new"
  printf '%-48s %-4s %6s %12s %9s %9s %9s %9s %10s\n' plan build views "peak MB" "wall s" precision recall fscore fused
  for plan in "$@"; do
    for build in old new; do
      bin=$old
      [ $build = new ] && bin=$new
      /usr/bin/time -f '%M %e' -o "$tmp/time" "$bin" eval --scene "$scene" --plan "$plan" --noise-seed 1 \
        --json "$tmp/eval.json" > "$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }
      read -r peak_kb wall_s < "$tmp/time"
      /usr/bin/python3 - "$tmp/eval.json" "$plan" "$build" "$peak_kb" "$wall_s" <<'EOF'
import json, sys
j = json.load(open(sys.argv[1]))
plan = json.load(open(sys.argv[2]))
views = sum(1 for v in plan["viewpoints"] if v["type"] == "capture")
print(f"{sys.argv[2].split('/')[-1]:<48} {sys.argv[3]:<4} {views:6d} {int(sys.argv[4]) / 1024:12.1f} "
      f"{float(sys.argv[5]):9.1f} {j['precision']:9.4f} {j['recall']:9.4f} {j['fscore']:9.4f} {j['points']['fused']:10d}")
EOF
    done
  done
} | tee "$out.tmp"
mv "$out.tmp" "$out"
