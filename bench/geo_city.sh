#!/usr/bin/env bash
# A real Dutch city block planned from a site drawn in WGS84 and exported (issue 16): the
# Delfshaven model (EPSG:28992, from ../shared/scenes; never committed) placed at the site's
# origin, the site from deploy/sites/delfshaven.geojson, the plan exported as QGroundControl
# mission, KML and GeoJSON, and the KML rendered to docs/results/delfshaven_plan_kml.png by
# bench/kml_picture.py (GDAL). Reduced cameras and 0.4 m voxels keep it to minutes on 2 cores.
#   bench/geo_city.sh [BUILD_DIR]
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD=${1:-$ROOT/build}
SHARED=${PLAN3D_SHARED_DIR:-$ROOT/../shared}
SCENE=$SHARED/scenes/cj_delfshaven_block150.obj
[ -f "$SCENE" ] || { echo "geo_city: $SCENE not found (set PLAN3D_SHARED_DIR)" >&2; exit 77; }
SITE=$ROOT/deploy/sites/delfshaven.geojson
OUT=$ROOT/out/delfshaven
mkdir -p "$OUT"
P3=$BUILD/bin/plan3d
# The model's tile origin in EPSG:28992 (its first line), and NAP -> WGS84 ellipsoidal heights
# (+43.3 m at Rotterdam, the geoid; plan3d packages no geoid).
head -1 "$SCENE" | grep -q "origin (CRS) 90857.150 435686.341" ||
  { echo "geo_city: unexpected tile origin in $SCENE" >&2; exit 1; }
PLACE=(--scene "$SCENE" --crs EPSG:28992 --crs-offset 90857.150,435686.341,43.3 --site "$SITE")
# The initial circle, flown (simulated) for the map and written as the first flight's mission: a
# 35 m radius keeps it off the crane's no-fly zone (the default radius would cross it, and
# plan3d pattern refuses that).
PATTERN=(--views 16 --radius 35)
CAM=(--width 300 --height 225 --focal 172.5 --resolution 0.4)
"$P3" map "${PLACE[@]}" "${PATTERN[@]}" "${CAM[@]}" --out "$OUT/map.ot" --json "$OUT/map.json"
"$P3" plan "${PLACE[@]}" "${PATTERN[@]}" "${CAM[@]}" --map "$OUT/map.ot" --candidates 1500 --budget-m 700 \
  --out "$OUT/plan.json" --json "$OUT/plan_summary.json"
for f in plan kml geojson; do "$P3" export --plan "$OUT/plan.json" --out "$OUT/plan.$f"; done
"$P3" pattern "${PLACE[@]}" "${PATTERN[@]}" --out "$OUT/initial.plan"
/usr/bin/python3 "$ROOT/bench/kml_picture.py" --kml "$OUT/plan.kml" --out "$ROOT/docs/results/delfshaven_plan_kml.png" \
  --mesh "$SCENE" --mesh-crs EPSG:28992 --mesh-offset 90857.150,435686.341
