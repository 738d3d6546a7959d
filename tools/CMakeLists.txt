add_subdirectory(plan3d)
