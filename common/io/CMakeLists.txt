plan3d_add_module(io
  SOURCES json_io.cpp colmap.cpp
  PUBLIC_DEPS plan3d::core plan3d::mapping nlohmann_json::nlohmann_json)
