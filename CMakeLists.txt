cmake_minimum_required(VERSION 3.18)
# C is needed by idlc_generate() (Cyclone's generated types are C).
project(plan3d VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLAN3D_BUILD_TESTS "Build the test suite" ON)
option(PLAN3D_BUILD_BENCH "Build the benchmarks" ON)
option(PLAN3D_BUILD_DDS "Build the DDS layer and the services" ON)
set(PLAN3D_SANITIZER "" CACHE STRING "Sanitizers to build with: '', 'asan-ubsan' or 'tsan'")
# Third-party material (real scenes, notes) lives beside the checkout and is never committed.
set(PLAN3D_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH
    "Folder with third-party scenes (scenes/*.obj); tests that need it register only if present")
if(DEFINED ENV{PLAN3D_SHARED_DIR})
  set(PLAN3D_SHARED_DIR "$ENV{PLAN3D_SHARED_DIR}")
endif()
get_filename_component(PLAN3D_SHARED_DIR "${PLAN3D_SHARED_DIR}" ABSOLUTE)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/Plan3dOptions.cmake)
include(cmake/Plan3dDependencies.cmake)

if(PLAN3D_BUILD_DDS)
  add_subdirectory(idl)  # before services/: services/dds links the generated types
endif()
add_subdirectory(common)
if(PLAN3D_BUILD_DDS)
  add_subdirectory(services)
endif()
add_subdirectory(tools)
if(PLAN3D_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(PLAN3D_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
