plan3d_add_module(io
  SOURCES json_io.cpp colmap.cpp graph_file.cpp plan_json.cpp plot.cpp ply.cpp
  PUBLIC_DEPS plan3d::core plan3d::mapping plan3d::motion plan3d::planning nlohmann_json::nlohmann_json
  PRIVATE_DEPS PNG::PNG)
