plan3d_add_module(motion
  SOURCES motion.cpp graph.cpp
  PUBLIC_DEPS plan3d::core plan3d::viewpoints plan3d::scoring
  PRIVATE_DEPS plan3d::ompl nanoflann::nanoflann TBB::tbb)
