# Warnings and sanitizers, as INTERFACE targets linked by every plan3d target.

add_library(plan3d_warnings INTERFACE)
add_library(plan3d::warnings ALIAS plan3d_warnings)
target_compile_options(plan3d_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor
    -Wcast-align -Woverloaded-virtual -Wnull-dereference -Wformat=2>)

add_library(plan3d_sanitizers INTERFACE)
add_library(plan3d::sanitizers ALIAS plan3d_sanitizers)
if(PLAN3D_SANITIZER STREQUAL "asan-ubsan")
  target_compile_options(plan3d_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(plan3d_sanitizers INTERFACE -fsanitize=address,undefined)
elseif(PLAN3D_SANITIZER STREQUAL "tsan")
  target_compile_options(plan3d_sanitizers INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(plan3d_sanitizers INTERFACE -fsanitize=thread)
elseif(PLAN3D_SANITIZER STREQUAL "fuzz")
  # libFuzzer's coverage instrumentation everywhere; only the driver links -fsanitize=fuzzer (its main).
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "PLAN3D_SANITIZER=fuzz needs clang (tools/fuzz configures it)")
  endif()
  target_compile_options(plan3d_sanitizers INTERFACE
    -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(plan3d_sanitizers INTERFACE -fsanitize=address,undefined)
elseif(NOT PLAN3D_SANITIZER STREQUAL "")
  message(FATAL_ERROR "PLAN3D_SANITIZER must be '', 'asan-ubsan', 'tsan' or 'fuzz', got '${PLAN3D_SANITIZER}'")
endif()

# plan3d_add_module(NAME SOURCES ... DEPS ...): one static library per module, aliased plan3d::NAME.
function(plan3d_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(plan3d_${name} STATIC ${ARG_SOURCES})
  add_library(plan3d::${name} ALIAS plan3d_${name})
  target_include_directories(plan3d_${name} PUBLIC ${PROJECT_SOURCE_DIR}/common)
  target_link_libraries(plan3d_${name}
    PUBLIC ${ARG_PUBLIC_DEPS} plan3d::sanitizers
    PRIVATE ${ARG_PRIVATE_DEPS} plan3d::warnings)
endfunction()
