plan3d_add_module(planning
  SOURCES objective.cpp problem.cpp optimizers.cpp trajectory.cpp plan.cpp milp.cpp patterns.cpp methods.cpp
  PUBLIC_DEPS plan3d::core plan3d::scene plan3d::viewpoints plan3d::motion
  PRIVATE_DEPS PkgConfig::CBC)
