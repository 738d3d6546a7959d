#pragma once
/// Point clouds as binary little-endian PLY (x, y, z as float), readable by CloudCompare,
/// MeshLab, Open3D and the Tanks and Temples evaluation scripts.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace plan3d {

void writePly(const std::string& path, const std::vector<Eigen::Vector3f>& points);

}  // namespace plan3d
