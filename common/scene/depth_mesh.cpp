#include "scene/depth_mesh.hpp"

#include <algorithm>
#include <cmath>

namespace plan3d {

TriangleMesh meshFromDepth(const std::vector<PosedDepth>& images, int stride, double max_relative_jump) {
  TriangleMesh mesh;
  stride = std::max(stride, 1);
  for (const PosedDepth& im : images) {
    const int w = (im.depth.width_px + stride - 1) / stride, h = (im.depth.height_px + stride - 1) / stride;
    std::vector<int64_t> vertex(static_cast<size_t>(w) * h, -1);
    std::vector<float> depth(static_cast<size_t>(w) * h, 0.f);
    const Eigen::Matrix3d r = im.world_from_camera.linear();
    const Vec3 t = im.world_from_camera.translation();
    for (int j = 0; j < h; ++j) {
      for (int i = 0; i < w; ++i) {
        const int u = std::min(i * stride, im.depth.width_px - 1), v = std::min(j * stride, im.depth.height_px - 1);
        const float z = im.depth.at(u, v);
        if (!(z > 0)) continue;
        depth[j * w + i] = z;
        vertex[j * w + i] = static_cast<int64_t>(mesh.vertices_m.size());
        mesh.vertices_m.push_back((r * (im.intrinsics.rayCamera(u, v) * z) + t).cast<float>());
      }
    }
    auto close = [&](int a, int b) {
      const float da = depth[a], db = depth[b];
      return std::abs(da - db) <= max_relative_jump * std::min(da, db);
    };
    for (int j = 0; j + 1 < h; ++j) {
      for (int i = 0; i + 1 < w; ++i) {
        const int a = j * w + i, b = a + 1, c = a + w, d = c + 1;
        if (vertex[a] < 0 || vertex[b] < 0 || vertex[c] < 0 || vertex[d] < 0) continue;
        if (!close(a, b) || !close(a, c) || !close(b, d) || !close(c, d) || !close(a, d)) continue;
        mesh.triangles.push_back({static_cast<uint32_t>(vertex[a]), static_cast<uint32_t>(vertex[c]),
                                  static_cast<uint32_t>(vertex[b])});
        mesh.triangles.push_back({static_cast<uint32_t>(vertex[b]), static_cast<uint32_t>(vertex[c]),
                                  static_cast<uint32_t>(vertex[d])});
      }
    }
  }
  return mesh;
}

}  // namespace plan3d
