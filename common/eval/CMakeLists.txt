plan3d_add_module(eval
  SOURCES evaluation.cpp
  PUBLIC_DEPS plan3d::core plan3d::scene TBB::tbb)
