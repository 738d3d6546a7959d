# The DDS services: thin adapters (IDL sample -> core types -> core call -> IDL sample).
# `plan3d serve <name>` runs one, `plan3d up` all of them in one process.
add_subdirectory(dds)
add_library(plan3d_services STATIC status.cpp requests.cpp scoring.cpp planner.cpp mapping.cpp map_snapshot.cpp graph.cpp
  map_sync.cpp)
add_library(plan3d::services ALIAS plan3d_services)
target_include_directories(plan3d_services PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(plan3d_services PUBLIC plan3d::dds plan3d::pipeline PRIVATE plan3d::warnings)
