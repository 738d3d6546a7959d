# Benchmarks: print side-by-side figures measured in one run; never part of the test suite.
function(plan3d_add_bench name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN} plan3d::warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
endfunction()

plan3d_add_bench(bench_integration plan3d::pipeline)
plan3d_add_bench(bench_scoring plan3d::pipeline plan3d::scoring plan3d::viewpoints plan3d::motion)
target_compile_definitions(bench_scoring PRIVATE PLAN3D_SHARED_DIR_DEFAULT="${PLAN3D_SHARED_DIR}")
plan3d_add_bench(bench_planner plan3d::pipeline)
plan3d_add_bench(bench_dds plan3d::services)
target_compile_definitions(bench_dds PRIVATE PLAN3D_SHARED_DIR_DEFAULT="${PLAN3D_SHARED_DIR}"
  PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}")
plan3d_add_bench(bench_gap plan3d::pipeline)
plan3d_add_bench(bench_snapshot plan3d::services)
plan3d_add_bench(bench_load_client plan3d::services)  # one client of bench/load.sh
