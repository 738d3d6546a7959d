#pragma once
// The benches' default scene: the largest mesh (by footprint) in the shared scenes folder
// (PLAN3D_SHARED_DIR, default set by CMake), else builtin:street.
#include <cstdlib>
#include <filesystem>
#include <string>

#include "scene/scene.hpp"

namespace plan3d::bench {

inline std::string largestSharedScene() {
  const char* env = std::getenv("PLAN3D_SHARED_DIR");
  const std::filesystem::path dir = std::filesystem::path(env ? env : PLAN3D_SHARED_DIR_DEFAULT) / "scenes";
  std::string best;
  double best_area = 0;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() != ".obj") continue;
    const Vec3 size = loadMesh(e.path().string()).bounds().size();
    if (size.x() * size.y() > best_area) {
      best_area = size.x() * size.y();
      best = e.path().string();
    }
  }
  return best.empty() ? "builtin:street" : best;
}

}  // namespace plan3d::bench
