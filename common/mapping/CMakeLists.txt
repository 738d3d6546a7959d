plan3d_add_module(mapping
  SOURCES observed_octree.cpp occupancy_map.cpp octree_data.cpp voxel_changes.cpp voxel_grid.cpp
  PUBLIC_DEPS plan3d::core plan3d::octomap TBB::tbb)
