#pragma once
/// Initial overhead patterns (Plan3D Sec. 3: a circle or meander at a safe altitude) and the
/// simulated capture of depth images along them.

#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/geometry.hpp"
#include "scene/raycaster.hpp"

namespace plan3d {

/// Views evenly spaced on a horizontal circle around the ROI centre, all looking at it.
struct CirclePattern {
  static constexpr int kDefaultViews = 20;  // Plan3D Sec. 5: 20 initial views
  double radius_m = 0;    ///< horizontal distance from the ROI centre
  double altitude_m = 0;  ///< above the ground
  int views = kDefaultViews;
  /// Radius and altitude scaled to the ROI: clear of the roof, the whole ROI in view.
  static CirclePattern defaultFor(const Box3& roi, double ground_z_m);
  void check(const std::string& field) const;
};

/// A lawnmower (boustrophedon) path over a rectangle centred on the ROI, looking at its centre.
struct MeanderPattern {
  static constexpr int kDefaultViews = 20;
  double extent_x_m = 0;
  double extent_y_m = 0;
  double altitude_m = 0;  ///< above the ground
  int views = kDefaultViews;
  static MeanderPattern defaultFor(const Box3& roi, double ground_z_m);
  void check(const std::string& field) const;
};

std::vector<ViewPose> circleViews(const Box3& roi, double ground_z_m, const CirclePattern& pattern);
std::vector<ViewPose> meanderViews(const Box3& roi, double ground_z_m, const MeanderPattern& pattern);

/// Renders a depth image at every view (ground truth, no noise). Hits beyond max_range_m are
/// dropped, like a stereo camera that gives no depth there.
std::vector<PosedDepth> simulateCapture(const MeshRaycaster& scene, const CameraIntrinsics& camera,
                                        const std::vector<ViewPose>& views, double max_range_m = 1e9);

}  // namespace plan3d
