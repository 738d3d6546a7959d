# IDL -> C types with idlc (Cyclone's C generator). All types are @final: XCDR1 like ROS 2.
# idlc_generate makes an INTERFACE library whose generated .c would be compiled into every
# consumer: it is wrapped once in a static library.
idlc_generate(TARGET plan3d_idl_generated
  FILES
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/builtin_interfaces.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/std_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/geometry_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/nav_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/geographic_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/octomap_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/sensor_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/visualization_msgs.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/ros/rmw_dds_common.idl
    ${CMAKE_CURRENT_SOURCE_DIR}/plan3d/plan3d_msgs.idl
  INCLUDES ${CMAKE_CURRENT_SOURCE_DIR}/ros
  DEFAULT_EXTENSIBILITY final)
add_library(plan3d_msgs STATIC)
add_library(plan3d::msgs ALIAS plan3d_msgs)
target_link_libraries(plan3d_msgs PRIVATE plan3d_idl_generated)
target_include_directories(plan3d_msgs PUBLIC $<TARGET_PROPERTY:plan3d_idl_generated,INTERFACE_INCLUDE_DIRECTORIES>)
target_link_libraries(plan3d_msgs PUBLIC CycloneDDS::ddsc)
