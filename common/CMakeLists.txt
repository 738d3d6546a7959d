# Core modules, bottom to top; each depends only on modules listed before it.
foreach(module core scene mapping viewpoints scoring motion planning eval io geo pipeline)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
