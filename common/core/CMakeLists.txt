plan3d_add_module(core
  SOURCES error.cpp geometry.cpp geodetic.cpp camera.cpp parallel.cpp files.cpp fields.cpp
  PUBLIC_DEPS Eigen3::Eigen TBB::tbb)
