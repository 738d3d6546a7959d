#include "io/ply.hpp"

#include "core/files.hpp"

namespace plan3d {

void writePly(const std::string& path, const std::vector<Eigen::Vector3f>& points) {
  writeFileAtomic(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment written by plan3d\nelement vertex " << points.size()
        << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    for (const auto& p : points) out.write(reinterpret_cast<const char*>(p.data()), 3 * sizeof(float));
  }, "ply file");
}

}  // namespace plan3d
