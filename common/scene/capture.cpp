#include "scene/capture.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"

namespace plan3d {
namespace {

// Far enough out that the whole ROI is in view, high enough to clear the roof.
double defaultAltitude(const Box3& roi, double ground_z_m) {
  const double extent = std::max(roi.size().x(), roi.size().y());
  return roi.max_m.z() - ground_z_m + std::max(8.0, 0.25 * extent);
}

void checkViews(int views, const std::string& field) {
  // 100,000 views would take hours to integrate; more is surely a mistake.
  if (views < 1 || views > 100000)
    throw InputError(field + ".views", toText(views), "must be within [1, 100000]");
}

}  // namespace

CirclePattern CirclePattern::defaultFor(const Box3& roi, double ground_z_m) {
  const double extent = std::max(roi.size().x(), roi.size().y());
  CirclePattern p;
  p.radius_m = 0.5 * roi.size().head<2>().norm() + std::max(8.0, 0.25 * extent);
  p.altitude_m = defaultAltitude(roi, ground_z_m);
  return p;
}

void CirclePattern::check(const std::string& field) const {
  requirePositive(radius_m, field + ".radius");
  requirePositive(altitude_m, field + ".altitude");
  checkViews(views, field);
}

MeanderPattern MeanderPattern::defaultFor(const Box3& roi, double ground_z_m) {
  MeanderPattern p;
  p.extent_x_m = roi.size().x() + 10.0;
  p.extent_y_m = roi.size().y() + 10.0;
  p.altitude_m = defaultAltitude(roi, ground_z_m);
  return p;
}

void MeanderPattern::check(const std::string& field) const {
  requirePositive(extent_x_m, field + ".extent_x");
  requirePositive(extent_y_m, field + ".extent_y");
  requirePositive(altitude_m, field + ".altitude");
  checkViews(views, field);
}

std::vector<ViewPose> circleViews(const Box3& roi, double ground_z_m, const CirclePattern& p) {
  p.check("circle");
  const Vec3 c = roi.center();
  std::vector<ViewPose> views;
  for (int i = 0; i < p.views; ++i) {
    const double a = 2.0 * kPi * i / p.views;
    const Vec3 pos(c.x() + p.radius_m * std::cos(a), c.y() + p.radius_m * std::sin(a),
                   ground_z_m + p.altitude_m);
    views.push_back(ViewPose::lookingAt(pos, c));
  }
  return views;
}

std::vector<ViewPose> meanderViews(const Box3& roi, double ground_z_m, const MeanderPattern& p) {
  p.check("meander");
  const Vec3 c = roi.center();
  // Rows along x, as square a grid as the extent allows.
  const int rows = std::max(1, static_cast<int>(std::lround(std::sqrt(p.views * p.extent_y_m / p.extent_x_m))));
  const int cols = (p.views + rows - 1) / rows;
  std::vector<ViewPose> views;
  for (int r = 0; r < rows && static_cast<int>(views.size()) < p.views; ++r) {
    const double y = rows == 1 ? c.y() : c.y() - p.extent_y_m / 2 + p.extent_y_m * r / (rows - 1);
    for (int k = 0; k < cols && static_cast<int>(views.size()) < p.views; ++k) {
      const int col = (r % 2 == 0) ? k : cols - 1 - k;  // snake: every other row reversed
      const double x = cols == 1 ? c.x() : c.x() - p.extent_x_m / 2 + p.extent_x_m * col / (cols - 1);
      views.push_back(ViewPose::lookingAt(Vec3(x, y, ground_z_m + p.altitude_m), c));
    }
  }
  return views;
}

std::vector<PosedDepth> simulateCapture(const MeshRaycaster& scene, const CameraIntrinsics& camera,
                                        const std::vector<ViewPose>& views, double max_range_m) {
  camera.check("camera");
  std::vector<PosedDepth> images;
  images.reserve(views.size());
  for (const ViewPose& v : views) {
    PosedDepth img;
    img.intrinsics = camera;
    img.world_from_camera = v.worldFromCamera();
    img.depth = scene.renderDepth(camera, img.world_from_camera, max_range_m);
    images.push_back(std::move(img));
  }
  return images;
}

}  // namespace plan3d
