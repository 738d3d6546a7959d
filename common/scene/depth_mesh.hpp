#pragma once
/// A coarse surface mesh from depth images: in simulation, the stand-in for the initial scan's
/// MVS mesh (Plan3D Sec. 3), so that normals exist only where the initial scan saw a surface.

#include <vector>

#include "core/camera.hpp"
#include "scene/mesh.hpp"

namespace plan3d {

/// Every stride-th pixel (with depth) becomes a vertex; each 2 x 2 block of vertices whose depths
/// differ by at most max_relative_jump (relative to the nearest) forms two triangles, so depth
/// discontinuities stay open.
TriangleMesh meshFromDepth(const std::vector<PosedDepth>& images, int stride = 8,
                           double max_relative_jump = 0.05);

}  // namespace plan3d
