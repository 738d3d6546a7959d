# The DDS layer: RAII over Cyclone's C API, ROS 2-style request/reply, core <-> message conversion.
# It sits with the services that use it; the transport-free core is exactly common/.
plan3d_add_module(dds
  SOURCES dds.cpp convert.cpp service.cpp ros_graph.cpp
  PUBLIC_DEPS plan3d::msgs plan3d::mapping plan3d::motion plan3d::planning plan3d::scene plan3d::io plan3d::geo)
target_include_directories(plan3d_dds PUBLIC ${PROJECT_SOURCE_DIR})
