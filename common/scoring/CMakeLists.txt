plan3d_add_module(scoring
  SOURCES surface.cpp observations.cpp scorer.cpp
  PUBLIC_DEPS plan3d::core plan3d::scene plan3d::mapping TBB::tbb)
