# End-to-end checks of the plan3d binary: exit codes and messages for good and bad input.
set(PLAN3D_CLI $<TARGET_FILE:plan3d>)
set(CLI_OUT ${CMAKE_BINARY_DIR}/test_out/cli)

function(plan3d_cli_test name expect_regex)
  add_test(NAME cli.${name} COMMAND ${PLAN3D_CLI} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
  if(expect_regex)
    set_tests_properties(cli.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${expect_regex}")
  endif()
endfunction()

# A failing command must exit non-zero with the named field: wrap it so both are checked.
function(plan3d_cli_error_test name expect_regex)
  string(REPLACE ";" "|" joined "${ARGN}")  # a list cannot cross the command line as is
  add_test(NAME cli.${name} COMMAND ${CMAKE_COMMAND}
    -DCMD=${PLAN3D_CLI} "-DARGS=${joined}" "-DEXPECT=${expect_regex}" -DOUT=${CLI_OUT}/${name}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
  set_tests_properties(cli.${name} PROPERTIES LABELS cli)
endfunction()

plan3d_cli_test(help "map" --help)
plan3d_cli_test(map_help "--pattern" map --help)
plan3d_cli_test(map_small "ROI voxels: [0-9]+ free" map --scene builtin:house --views 4 --width 150 --height 112
  --focal 86.25 --max-range 40 --out ${CLI_OUT}/map.ot --json ${CLI_OUT}/map.json)
plan3d_cli_error_test(missing_scene_file "scene = /nonexistent/x.obj: no such file"
  map --scene /nonexistent/x.obj --out ${CLI_OUT}/missing/map.ot)
plan3d_cli_error_test(malformed_mesh "scene = .*malformed.obj"
  map --scene ${CMAKE_CURRENT_SOURCE_DIR}/../data/malformed.obj --out ${CLI_OUT}/malformed/map.ot)
plan3d_cli_error_test(bad_roi "--roi.max.x = -1: must be greater than --roi.min.x"
  map --roi 0,0,0,-1,1,1 --out ${CLI_OUT}/bad_roi/map.ot)
plan3d_cli_error_test(bad_roi_text "not a number"
  map --roi 0,0,zero,1,1,1 --out ${CLI_OUT}/bad_roi_text/map.ot)
plan3d_cli_error_test(unknown_builtin "unknown built-in scene" map --scene builtin:castle --out ${CLI_OUT}/castle/map.ot)
plan3d_cli_error_test(bad_pattern "pattern = spiral" map --pattern spiral --out ${CLI_OUT}/spiral/map.ot)
plan3d_cli_error_test(bad_colmap "no such folder"
  map --colmap /nonexistent/workspace --out ${CLI_OUT}/colmap/map.ot)

plan3d_cli_test(graph_small "graph: builtin:house, [0-9]+ candidates" graph --views 6 --width 120 --height 90
  --focal 69 --candidates 300 --out ${CLI_OUT}/graph.bin --json ${CLI_OUT}/graph.json --list)
plan3d_cli_error_test(graph_bad_k "graph.k_neighbors = 0" graph --k 0 --out ${CLI_OUT}/bad_k/graph.bin)
plan3d_cli_error_test(graph_bad_alpha "graph.alpha = 2" graph --alpha 2 --out ${CLI_OUT}/bad_alpha/graph.bin)
plan3d_cli_error_test(graph_bad_candidates "candidates.max_count = -5" graph --candidates -5 --out ${CLI_OUT}/bad_c/graph.bin)
plan3d_cli_error_test(graph_missing_map "map file = /nonexistent/map.ot: no such file"
  graph --map /nonexistent/map.ot --out ${CLI_OUT}/missing_map/graph.bin)
plan3d_cli_error_test(graph_bad_normals "scene = /nonexistent/mesh.ply: no such file"
  graph --views 4 --width 60 --height 45 --focal 35 --normals /nonexistent/mesh.ply --out ${CLI_OUT}/bad_normals/graph.bin)

set(SMALL_JOB --views 6 --width 120 --height 90 --focal 69 --candidates 300)
# The default method is the portfolio, and the summary names the seed it kept.
plan3d_cli_test(plan_small "plan: portfolio \\(grown from (recursive|cost-benefit|greedy-tour|greedy)\\).*recheck ok"
  plan ${SMALL_JOB} --budget-m 120 --local-search 20
  --out ${CLI_OUT}/plan.json --json ${CLI_OUT}/plan_summary.json)
plan3d_cli_test(plan_time_budget "budget 200 s" plan ${SMALL_JOB} --budget-s 200 --method cost-benefit
  --out ${CLI_OUT}/plan_time.json)
plan3d_cli_test(plan_pattern "plan: circle" plan ${SMALL_JOB} --budget-m 300 --method circle
  --out ${CLI_OUT}/plan_circle.json)
plan3d_cli_test(plan_improved "plan: recursive\\+improved .*recheck ok" plan ${SMALL_JOB} --budget-m 120
  --local-search 20 --method recursive+improved --out ${CLI_OUT}/plan_improved.json)
plan3d_cli_error_test(plan_negative_budget "budget_m = -3: must be greater than 0"
  plan --budget-m -3 --out ${CLI_OUT}/neg/plan.json)
plan3d_cli_error_test(plan_nan_budget "budget_m = nan: must be a finite number"
  plan --budget-m nan --out ${CLI_OUT}/nan/plan.json)
plan3d_cli_error_test(plan_unknown_method "method = teleport: unknown"
  plan --method teleport --out ${CLI_OUT}/teleport/plan.json)
plan3d_cli_error_test(plan_two_budgets "--budget-m excludes --budget-s"
  plan --budget-m 100 --budget-s 100 --out ${CLI_OUT}/two/plan.json)
plan3d_cli_error_test(plan_bad_objective "objective = fancy: must be paper, uncertainty or best-views"
  plan --objective fancy --out ${CLI_OUT}/bad_objective/plan.json)
plan3d_cli_error_test(plan_bad_home "--home = 1,2: expected 3 numbers \\(x,y,z\\), got 2" plan --home 1,2 --out ${CLI_OUT}/home/plan.json)
plan3d_cli_error_test(plan_missing_graph "graph file = /nonexistent/g.bin: no such file"
  plan ${SMALL_JOB} --graph /nonexistent/g.bin --out ${CLI_OUT}/nograph/plan.json)

# Evaluation and the bench (issue 5): a small plan scored, a small bench written, bad options named.
set_tests_properties(cli.plan_small PROPERTIES FIXTURES_SETUP small_plan)
plan3d_cli_test(eval_small "F-score [0-9.]+%" eval --width 120 --height 90 --focal 69 --gt-spacing 0.02
  --plan ${CLI_OUT}/plan.json --json ${CLI_OUT}/eval.json --save-clouds ${CLI_OUT}/clouds)
set_tests_properties(cli.eval_small PROPERTIES FIXTURES_REQUIRED small_plan)
plan3d_cli_error_test(eval_missing_plan "plan = /nonexistent/p.json: no such file" eval --plan /nonexistent/p.json)
# Options are checked before the plan is read (these must not depend on plan_small having run).
plan3d_cli_error_test(eval_bad_delta "eval.delta = 0: must be within" eval --plan /nonexistent/p.json --delta 0)
plan3d_cli_error_test(eval_bad_min_views "fusion.min_views = 0" eval --plan /nonexistent/p.json --min-views 0)
plan3d_cli_error_test(bench_bad_delta "eval.delta = -1: must be within" bench --delta -1 --out ${CLI_OUT}/bench_bad_delta)
plan3d_cli_error_test(graph_bad_resolution_falloff "scoring.resolution_falloff_per_px = -1: must not be negative"
  graph --resolution-falloff -1 --out ${CLI_OUT}/graph_bad_falloff.bin)
plan3d_cli_error_test(bench_bad_objective "objective = fancy: must be paper, uncertainty or best-views"
  bench --objective fancy --out ${CLI_OUT}/bench_bad_objective)
plan3d_cli_test(bench_small "wrote .*results.md" bench ${SMALL_JOB} --budget-m 120 --methods "small circle,greedy,recursive"
  --budget-fractions 0.5,1 --local-search 20 --gt-spacing 0.02 --out ${CLI_OUT}/bench)
# A plan another method already gave is not evaluated again: the portfolio's is one of its seeds'
# (listed before it), so its row reuses that evaluation and says whose.
plan3d_cli_test(bench_reuses_evaluation "portfolio .*\\(the plan of .*: its evaluation\\)" bench ${SMALL_JOB}
  --budget-m 120 --methods "greedy+improved,cost-benefit+improved,greedy-tour+improved,recursive+improved,portfolio"
  --budget-fractions 1 --local-search 20 --gt-spacing 0.02 --out ${CLI_OUT}/bench_reuse)
# The plans do not depend on the noise seed: --more-noise-seeds evaluates them under more seeds,
# each into its folder, with the tables separate runs give.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli.bench_more_noise_seeds
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bench_noise_seeds.py ${PLAN3D_CLI}
                   ${CLI_OUT}/bench_noise_seeds)
  set_tests_properties(cli.bench_more_noise_seeds PROPERTIES LABELS cli)
endif()
# A method's +improved row improves the path its published row planned (not planned again).
plan3d_cli_test(bench_hands_published_path "cost-benefit \\+improved .*\\(improved cost-benefit's planned path\\)"
  bench ${SMALL_JOB} --budget-m 120 --methods "cost-benefit,cost-benefit+improved" --budget-fractions 1
  --local-search 20 --gt-spacing 0.02 --out ${CLI_OUT}/bench_hand)
plan3d_cli_error_test(bench_more_out_missing "--more-out = 0 folders: must name one folder per --more-noise-seeds"
  bench --more-noise-seeds 2 --out ${CLI_OUT}/bench_more_bad)
plan3d_cli_error_test(bench_more_out_same "--more-out = .*/bench_more_c/: must be a folder of its own"
  bench --more-noise-seeds 2 --more-out ${CLI_OUT}/bench_more_c/ --out ${CLI_OUT}/bench_more_c)
plan3d_cli_error_test(bench_more_seed_repeated "--more-noise-seeds = 1: repeats a noise seed"
  bench --more-noise-seeds 1 --more-out ${CLI_OUT}/bench_more_b --out ${CLI_OUT}/bench_more_a)
plan3d_cli_error_test(plan_bad_distance_cache "distance_cache_mb = 0: must be within"
  plan --distance-cache-mb 0 --out ${CLI_OUT}/plan_bad_cache.json)
plan3d_cli_error_test(bench_bad_fraction "--budget-fractions = 0.5,x: \"x\" is not a number"
  bench --budget-fractions 0.5,x --out ${CLI_OUT}/bench_bad)
plan3d_cli_error_test(bench_unknown_method "--methods = teleport: matches no method"
  bench --methods teleport --out ${CLI_OUT}/bench_teleport)

# A saved graph is used only with the map it was built on (issue 14).
set_tests_properties(cli.graph_small PROPERTIES FIXTURES_SETUP small_graph)
set_tests_properties(cli.map_small PROPERTIES FIXTURES_SETUP small_map)
plan3d_cli_error_test(plan_graph_of_another_map "graph file .*was built on another map"
  plan --map ${CLI_OUT}/map.ot --graph ${CLI_OUT}/graph.bin --out ${CLI_OUT}/other_map/plan.json)
set_tests_properties(cli.plan_graph_of_another_map PROPERTIES FIXTURES_REQUIRED "small_graph;small_map")

# serve and up take only the options of the services they run (issue 14).
if(PLAN3D_BUILD_DDS)
  plan3d_cli_error_test(serve_planner_rejects_graph_options "not expected: .*--candidates"
    serve planner --candidates 300)
  plan3d_cli_error_test(serve_scoring_rejects_site_options "not expected: .*--site"
    serve scoring --site site.json)
  plan3d_cli_error_test(call_plan_bad_home "--home = 1,2,z: \"z\" is not a number"
    call plan --home 1,2,z --wait-service 0)
  # A site for a request is read and checked here, before anything is sent.
  plan3d_cli_error_test(call_plan_bad_site "origin.latitude_deg = 95: must be within \\[-90, 90\\]"
    call plan --site ${CMAKE_CURRENT_SOURCE_DIR}/../data/geo/bad_latitude.json --wait-service 0)
  # plan3d fly refuses bad input before it joins the domain (no DDS traffic from these).
  plan3d_cli_error_test(fly_missing_plan "plan = /nonexistent/p.json: no such file"
    fly --scene builtin:house --plan /nonexistent/p.json)
  plan3d_cli_error_test(fly_bad_rate "rate_hz = -1: must be within \\[0, 1000\\]" fly --rate-hz -1)
  plan3d_cli_error_test(fly_bad_pattern "pattern = spiral: must be circle, meander or auto" fly --pattern spiral)
  plan3d_cli_error_test(fly_plan_and_pattern "--pattern excludes --plan"
    fly --plan /nonexistent/p.json --pattern circle)
  plan3d_cli_error_test(fly_bad_depth_noise "depth_noise_per_m2 = -0.1: must be within" fly --depth-noise -0.1)
  plan3d_cli_error_test(fly_bad_wait "wait_integrated_s = nan: must be a finite number" fly --wait-integrated nan)
  plan3d_cli_error_test(echo_save_not_a_map "save = x.ot: only the octomap topic holds a map"
    echo plan --save x.ot)
endif()

# A plan that fails its safety recheck never leaves as a plan (issue 17): a saved map and graph
# planned under a no-fly zone that covers the flight space above 3 m (the graph's views are
# inside it) give a rejected file, no plan file and a non-zero exit.
plan3d_cli_test(map_for_graph "ROI voxels" map --views 6 --width 120 --height 90 --focal 69 --out ${CLI_OUT}/pair/map.ot)
plan3d_cli_test(graph_on_map "graph: builtin:house" graph ${SMALL_JOB} --map ${CLI_OUT}/pair/map.ot
  --out ${CLI_OUT}/pair/graph.bin)
set_tests_properties(cli.map_for_graph PROPERTIES FIXTURES_SETUP pair_map)
set_tests_properties(cli.graph_on_map PROPERTIES FIXTURES_REQUIRED pair_map FIXTURES_SETUP pair_graph)
string(REPLACE ";" "|" rejected_args "plan;--map;${CLI_OUT}/pair/map.ot;--graph;${CLI_OUT}/pair/graph.bin;--no-fly;-100,-100,3,100,100,100;--out;${CLI_OUT}/rejected/plan.json")
add_test(NAME cli.plan_failing_recheck_is_rejected COMMAND ${CMAKE_COMMAND}
  -DCMD=${PLAN3D_CLI} "-DARGS=${rejected_args}" "-DEXPECT=failed its safety recheck" -DOUT=${CLI_OUT}/rejected
  -DPLAN=${CLI_OUT}/rejected/plan.json -DREJECTED=${CLI_OUT}/rejected/plan.rejected.json
  -P ${CMAKE_CURRENT_SOURCE_DIR}/expect_failure.cmake)
set_tests_properties(cli.plan_failing_recheck_is_rejected PROPERTIES LABELS cli FIXTURES_REQUIRED pair_graph)

# Issue 16: WGS84 sites, exports and the initial pattern as a mission. The exports are read back
# by OGR in test_geo; here the commands' own checks and the files they must refuse to write.
set(GEO_SITE ${PROJECT_SOURCE_DIR}/deploy/sites/house_delft.json)
set_tests_properties(cli.plan_failing_recheck_is_rejected PROPERTIES FIXTURES_SETUP rejected_plan)
foreach(fmt plan kml geojson csv waypoints)
  plan3d_cli_test(export_${fmt} "export: [0-9]+ waypoints .*wrote" export --plan ${CLI_OUT}/plan.json --site ${GEO_SITE}
    --out ${CLI_OUT}/export/plan.${fmt})
  set_tests_properties(cli.export_${fmt} PROPERTIES FIXTURES_REQUIRED small_plan FIXTURES_SETUP export_${fmt})
endforeach()
# gdal-bin's ogrinfo, a reader independent of plan3d, sees the path, the views and the zones.
find_program(OGRINFO ogrinfo)
if(OGRINFO)
  add_test(NAME cli.export_kml_ogrinfo COMMAND ${OGRINFO} -ro -al ${CLI_OUT}/export/plan.kml)
  set_tests_properties(cli.export_kml_ogrinfo PROPERTIES LABELS cli FIXTURES_REQUIRED export_kml
    PASS_REGULAR_EXPRESSION "LINESTRING Z.*POINT Z.*heading_deg.*POLYGON Z")
  add_test(NAME cli.export_geojson_ogrinfo COMMAND ${OGRINFO} -ro -al ${CLI_OUT}/export/plan.geojson)
  set_tests_properties(cli.export_geojson_ogrinfo PROPERTIES LABELS cli FIXTURES_REQUIRED export_geojson
    PASS_REGULAR_EXPRESSION "LINESTRING Z.*gimbal_pitch_deg.*POLYGON")
endif()
plan3d_cli_error_test(export_without_origin "= missing: an export needs the site.s WGS84 origin"
  export --plan ${CLI_OUT}/plan.json --out ${CLI_OUT}/export_no_origin/plan.plan)
set_tests_properties(cli.export_without_origin PROPERTIES FIXTURES_REQUIRED small_plan)
plan3d_cli_error_test(export_failed_plan "check.ok = false: the plan failed its safety recheck"
  export --plan ${CLI_OUT}/rejected/plan.rejected.json --site ${GEO_SITE} --out ${CLI_OUT}/export_failed/plan.plan)
set_tests_properties(cli.export_failed_plan PROPERTIES FIXTURES_REQUIRED rejected_plan)
# A plan carries its site's origin (plan.json "origin"): it exports without the site file, and
# not with a site of another origin (issue 16 part 5).
plan3d_cli_test(plan_geo "plan: .*recheck ok" plan ${SMALL_JOB} --budget-m 120 --site ${GEO_SITE}
  --out ${CLI_OUT}/geo/plan.json)
set_tests_properties(cli.plan_geo PROPERTIES FIXTURES_SETUP geo_plan)
plan3d_cli_test(export_with_plan_origin "export: [0-9]+ waypoints .*home 5[12][.][0-9]+, 4[.]3[67]" export --plan ${CLI_OUT}/geo/plan.json
  --out ${CLI_OUT}/geo/plan.plan)
set_tests_properties(cli.export_with_plan_origin PROPERTIES FIXTURES_REQUIRED geo_plan)
plan3d_cli_error_test(export_other_origin "plan.json.origin = 52.0000000, 4.3700000, 45.000 m: differs from the site's origin \\(52.0005000"
  export --plan ${CLI_OUT}/geo/plan.json --site ${CMAKE_CURRENT_SOURCE_DIR}/../data/geo/other_origin.json
  --out ${CLI_OUT}/export_other_origin/plan.plan)
set_tests_properties(cli.export_other_origin PROPERTIES FIXTURES_REQUIRED geo_plan)
plan3d_cli_error_test(export_bad_format "--format: gpx not in" export --plan ${CLI_OUT}/plan.json --format gpx
  --out ${CLI_OUT}/export_gpx/plan.gpx)
plan3d_cli_test(pattern_circle "pattern: circle, 20 views.*check ok.*wrote" pattern --site ${GEO_SITE}
  --out ${CLI_OUT}/pattern/initial.plan)
plan3d_cli_test(pattern_meander_kml "pattern: meander.*check ok.*KML" pattern --site ${GEO_SITE} --pattern meander
  --out ${CLI_OUT}/pattern/meander.kml)
# A real site drawn in WGS84, no mesh: the first flight's mission from the site alone.
plan3d_cli_test(pattern_real_site "pattern: circle, 16 views.*check ok.*wrote" pattern
  --site ${PROJECT_SOURCE_DIR}/deploy/sites/delfshaven.geojson --views 16 --radius 35
  --out ${CLI_OUT}/pattern_real/initial.plan)
plan3d_cli_error_test(pattern_through_no_fly "the circle pattern failed its check: no mission written"
  pattern --site ${GEO_SITE} --no-fly 10,-60,0,60,60,60 --out ${CLI_OUT}/pattern_no_fly/initial.plan)
plan3d_cli_error_test(site_latitude_out_of_range "origin.latitude_deg = 95: must be within \\[-90, 90\\]"
  map --site ${CMAKE_CURRENT_SOURCE_DIR}/../data/geo/bad_latitude.json --out ${CLI_OUT}/bad_lat/map.ot)
plan3d_cli_error_test(scene_unknown_crs "scene_crs = EPSG:999999: unknown CRS"
  map --scene ${CMAKE_CURRENT_SOURCE_DIR}/../data/malformed.obj --crs EPSG:999999 --site ${GEO_SITE}
  --out ${CLI_OUT}/bad_crs/map.ot)
# A Dutch city model in EPSG:28992 placed at a site drawn in WGS84 (only where ../shared has it):
# its initial circle is checked against the mesh, the flight area and the crane's no-fly zone.
set(DELFSHAVEN ${PLAN3D_SHARED_DIR}/scenes/cj_delfshaven_block150.obj)
if(EXISTS ${DELFSHAVEN})
  set(DELFSHAVEN_PLACE --scene ${DELFSHAVEN} --crs EPSG:28992 --crs-offset 90857.150,435686.341,43.3
    --site ${PROJECT_SOURCE_DIR}/deploy/sites/delfshaven.geojson)
  plan3d_cli_test(pattern_delfshaven "pattern: circle, 16 views.*check ok" pattern ${DELFSHAVEN_PLACE}
    --views 16 --radius 35 --out ${CLI_OUT}/delfshaven/initial.plan)
  set_tests_properties(cli.pattern_delfshaven PROPERTIES LABELS "cli;shared")
  plan3d_cli_error_test(pattern_delfshaven_crane "segment [0-9]+ leaves the flight space or touches a no-fly zone"
    pattern ${DELFSHAVEN_PLACE} --views 16 --out ${CLI_OUT}/delfshaven_crane/initial.plan)
  set_tests_properties(cli.pattern_delfshaven_crane PROPERTIES LABELS "cli;shared")
endif()

# docs/FIELD.md's COLMAP commands name subcommands and options this machine's colmap has.
find_program(PLAN3D_COLMAP colmap)
find_package(Python3 COMPONENTS Interpreter)
if(PLAN3D_COLMAP AND Python3_Interpreter_FOUND)
  add_test(NAME cli.field_colmap_commands
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/colmap_commands.py
                   ${PROJECT_SOURCE_DIR}/docs/FIELD.md ${PLAN3D_COLMAP})
  set_tests_properties(cli.field_colmap_commands PROPERTIES LABELS cli)
endif()
