plan3d_add_module(pipeline
  SOURCES job.cpp graph_build.cpp plan_job.cpp prepare.cpp evaluate.cpp flight.cpp
  PUBLIC_DEPS plan3d::core plan3d::scene plan3d::mapping plan3d::viewpoints plan3d::scoring plan3d::motion plan3d::planning plan3d::eval plan3d::io plan3d::geo)
