# One test binary per module; each Catch2 test case is its own CTest entry.
add_library(plan3d_test_main STATIC test_main.cpp)
target_link_libraries(plan3d_test_main PUBLIC Catch2::Catch2 plan3d::core)

function(plan3d_add_test name)
  cmake_parse_arguments(ARG "" "ENV" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE plan3d_test_main ${ARG_DEPS} plan3d::warnings)
  target_compile_definitions(${name} PRIVATE
    PLAN3D_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(ARG_ENV)
    catch_discover_tests(${name} PROPERTIES LABELS ${name} ENVIRONMENT "${ARG_ENV}")
  else()
    catch_discover_tests(${name} PROPERTIES LABELS ${name})
  endif()
endfunction()
set(PLAN3D_LOOPBACK_DDS "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")

plan3d_add_test(test_core SOURCES core/test_geometry.cpp core/test_camera.cpp DEPS plan3d::core)
plan3d_add_test(test_scene SOURCES scene/test_scene.cpp scene/test_raycaster.cpp scene/test_capture.cpp
  DEPS plan3d::scene)
plan3d_add_test(test_mapping SOURCES mapping/test_sensor_model.cpp mapping/test_integration.cpp
  mapping/test_map_io.cpp DEPS plan3d::mapping plan3d::scene)
plan3d_add_test(test_viewpoints SOURCES viewpoints/test_candidates.cpp DEPS plan3d::pipeline plan3d::viewpoints)
plan3d_add_test(test_scoring SOURCES scoring/test_information.cpp scoring/test_scorer.cpp
  DEPS plan3d::pipeline plan3d::scoring plan3d::viewpoints)
plan3d_add_test(test_motion SOURCES motion/test_graph.cpp DEPS plan3d::pipeline)
plan3d_add_test(test_planning SOURCES planning/test_objective.cpp planning/test_optimizers.cpp
  planning/test_plan.cpp planning/test_patterns.cpp DEPS plan3d::pipeline)
# The shared builtin:house fixture (house_fixture.hpp).
foreach(t test_viewpoints test_scoring test_motion test_planning)
  target_include_directories(${t} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
plan3d_add_test(test_eval SOURCES eval/test_eval.cpp DEPS plan3d::eval)
plan3d_add_test(test_dds SOURCES dds/test_wire.cpp dds/test_services.cpp dds/test_defaults.cpp dds/test_ros_graph.cpp
  dds/test_map_sync.cpp
  DEPS plan3d::dds plan3d::services ENV ${PLAN3D_LOOPBACK_DDS})
target_compile_definitions(test_dds PRIVATE PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(test_dds plan3d)  # test_defaults runs the CLI
# The services as real processes, on loopback only.
add_executable(test_dds_processes dds/test_processes.cpp)
target_link_libraries(test_dds_processes PRIVATE plan3d_test_main plan3d::io plan3d::dds plan3d::services plan3d::warnings)
target_compile_definitions(test_dds_processes PRIVATE PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}"
  PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_dds_processes plan3d)
catch_discover_tests(test_dds_processes PROPERTIES LABELS test_dds_processes
  ENVIRONMENT ${PLAN3D_LOOPBACK_DDS} SKIP_RETURN_CODE 77)
# Faults survived: the planner and the mapping service killed with SIGKILL mid-work, as processes.
plan3d_add_test(test_faults SOURCES dds/test_faults.cpp DEPS plan3d::services ENV ${PLAN3D_LOOPBACK_DDS})
target_compile_definitions(test_faults PRIVATE PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_faults plan3d)
# The plan in WGS84 over DDS (rt/plan3d/geo_path) with the planner and the CLI as processes on
# loopback, the test itself as the ground station reading the topics.
add_executable(test_geo_dds dds/test_geo_dds.cpp)
target_link_libraries(test_geo_dds PRIVATE plan3d_test_main plan3d::services plan3d::warnings)
target_compile_definitions(test_geo_dds PRIVATE PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}"
  PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_geo_dds plan3d)
catch_discover_tests(test_geo_dds PROPERTIES LABELS "test_geo_dds;test_dds_processes" ENVIRONMENT ${PLAN3D_LOOPBACK_DDS})
# DDS Security (deploy/security, tools/make-security) with real processes on loopback; needs openssl.
find_program(PLAN3D_OPENSSL openssl)
if(PLAN3D_BUILD_DDS AND PLAN3D_OPENSSL)
  add_executable(test_dds_security dds/test_security.cpp)
  target_link_libraries(test_dds_security PRIVATE plan3d_test_main plan3d::io plan3d::warnings)
  target_compile_definitions(test_dds_security PRIVATE PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}"
    PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_dds_security plan3d)
  catch_discover_tests(test_dds_security PROPERTIES LABELS test_dds_security ENVIRONMENT ${PLAN3D_LOOPBACK_DDS}
    SKIP_RETURN_CODE 77)
else()
  message(STATUS "No DDS or no openssl: DDS Security tests (test_dds_security) not registered")
endif()
# plan3d fly (the simulated drone) against the mapping service, as processes on loopback.
if(PLAN3D_BUILD_DDS)
  add_executable(test_fly dds/test_fly.cpp)
  target_link_libraries(test_fly PRIVATE plan3d_test_main plan3d::pipeline plan3d::dds plan3d::warnings)
  target_compile_definitions(test_fly PRIVATE PLAN3D_BINARY_DIR="${CMAKE_BINARY_DIR}"
    PLAN3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(test_fly plan3d)
  catch_discover_tests(test_fly PROPERTIES LABELS test_fly ENVIRONMENT ${PLAN3D_LOOPBACK_DDS})
endif()
plan3d_add_test(test_pipeline SOURCES pipeline/test_flight.cpp pipeline/test_stop.cpp DEPS plan3d::pipeline)
plan3d_add_test(test_io SOURCES io/test_colmap.cpp io/test_site.cpp DEPS plan3d::pipeline)
# Geo: GDAL/OGR reads the exports back, GeographicLib's geodesics check the frame.
plan3d_add_test(test_geo SOURCES geo/test_enu.cpp geo/test_geo_site.cpp geo/test_mission.cpp geo/test_colmap_geo.cpp
  DEPS plan3d::pipeline GDAL::GDAL)
target_include_directories(test_geo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})

# Real third-party scenes (../shared/scenes): one test per file, only when they are there.
file(GLOB PLAN3D_SHARED_SCENES ${PLAN3D_SHARED_DIR}/scenes/*.obj)
if(PLAN3D_SHARED_SCENES)
  add_executable(test_shared_scene scene/test_shared_scene.cpp)
  target_link_libraries(test_shared_scene PRIVATE plan3d_test_main plan3d::scene plan3d::warnings)
  foreach(scene_file ${PLAN3D_SHARED_SCENES})
    get_filename_component(scene_name ${scene_file} NAME_WE)
    add_test(NAME shared_scene_loads_and_renders.${scene_name} COMMAND test_shared_scene)
    set_tests_properties(shared_scene_loads_and_renders.${scene_name} PROPERTIES
      ENVIRONMENT "PLAN3D_SCENE_FILE=${scene_file}" LABELS shared)
  endforeach()
  # Patterns over the city windows (the 150-200 m blocks: where they used to leave the flight area).
  foreach(scene_name cj_delfshaven_block150 cj_denhaag_block150 cj_munich_LOD2_4424_5482_solid)
    set(scene_file ${PLAN3D_SHARED_DIR}/scenes/${scene_name}.obj)
    if(EXISTS ${scene_file})
      add_test(NAME shared_scene_patterns_fly.${scene_name} COMMAND test_planning "[shared]")
      set_tests_properties(shared_scene_patterns_fly.${scene_name} PROPERTIES
        ENVIRONMENT "PLAN3D_SCENE_FILE=${scene_file}" LABELS shared)
    endif()
  endforeach()
else()
  message(STATUS "No scenes in ${PLAN3D_SHARED_DIR}/scenes: shared-scene tests not registered")
endif()

add_subdirectory(cli)
add_subdirectory(fuzz)

# Every figure quoted in README.md, docs/PLANNER.md and docs/RESULTS.md against its bench output
# file (bench/check_docs.py; text only, well under a second), and the check's own self-test.
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME check_docs COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/check_docs.py ${PROJECT_SOURCE_DIR})
  add_test(NAME check_docs_self_test COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/check_docs.py --self-test)
  # The comparison protocol's rule (bold only outside every other method's range, else tie).
  add_test(NAME protocol_rule_self_test COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/protocol.py --self-test)
  # The cross-scene summary's verdicts, with and without the MILP added to a folder.
  add_test(NAME protocol_summary_self_test
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/protocol_summary.py --self-test)
  # The MILP status list: proven and time-limit plans counted once per plan made.
  add_test(NAME milp_status_self_test COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/bench/milp_status.py --self-test)
  set_tests_properties(check_docs check_docs_self_test protocol_rule_self_test protocol_summary_self_test
                       milp_status_self_test PROPERTIES LABELS docs)
endif()
