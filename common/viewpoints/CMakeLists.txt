plan3d_add_module(viewpoints
  SOURCES candidates.cpp
  PUBLIC_DEPS plan3d::core plan3d::mapping)
