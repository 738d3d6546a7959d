# All third-party dependencies come from Debian 12's packages (see tools/deps.sh).

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB 2021 REQUIRED COMPONENTS tbb)
find_package(embree 3.13 REQUIRED)
find_package(octomap 1.9 REQUIRED)
find_package(assimp 5.2 REQUIRED)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nanoflann 1.4 REQUIRED)
find_package(PNG REQUIRED)
find_package(PkgConfig REQUIRED)

# OMPL: its config exports only variables, and OMPL_LIBRARIES lists Boost dev links that are not
# installed. libompl.so (the first entry) pulls its Boost runtime itself.
find_package(ompl 1.5 REQUIRED)
list(GET OMPL_LIBRARIES 0 PLAN3D_OMPL_LIBRARY)
add_library(plan3d_ompl INTERFACE)
add_library(plan3d::ompl ALIAS plan3d_ompl)
target_include_directories(plan3d_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(plan3d_ompl INTERFACE ${PLAN3D_OMPL_LIBRARY} Eigen3::Eigen)

# COIN-OR CBC (MILP baselines) through pkg-config.
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc osi-clp)

# Geodesy and GIS: GeographicLib (the ENU frame) through pkg-config (its Debian CMake module
# sets variables only), GDAL/OGR (site polygons, PROJ for projected CRSs) through its config.
pkg_check_modules(GEOGRAPHICLIB REQUIRED IMPORTED_TARGET geographiclib)
find_package(GDAL 3.6 CONFIG REQUIRED)

# Octomap targets carry no namespace; wrap them once.
add_library(plan3d_octomap INTERFACE)
add_library(plan3d::octomap ALIAS plan3d_octomap)
target_link_libraries(plan3d_octomap INTERFACE octomap octomath)

if(PLAN3D_BUILD_DDS)
  find_package(CycloneDDS 0.10 REQUIRED)
endif()

if(PLAN3D_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  include(Catch)
endif()
