plan3d_add_module(dds
  SOURCES dds.cpp convert.cpp service.cpp
  PUBLIC_DEPS plan3d::msgs plan3d::mapping plan3d::motion plan3d::planning plan3d::scene)
