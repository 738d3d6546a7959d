file(GLOB PLAN3D_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(plan3d ${PLAN3D_CLI_SOURCES})
target_link_libraries(plan3d PRIVATE plan3d::pipeline CLI11::CLI11 plan3d::warnings)
