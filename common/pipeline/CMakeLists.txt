plan3d_add_module(pipeline
  SOURCES job.cpp
  PUBLIC_DEPS plan3d::core plan3d::scene plan3d::mapping plan3d::io)
