plan3d_add_module(planning
  SOURCES objective.cpp problem.cpp optimizers.cpp trajectory.cpp plan.cpp milp.cpp
  PUBLIC_DEPS plan3d::core plan3d::motion
  PRIVATE_DEPS PkgConfig::CBC)
