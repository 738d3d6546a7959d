#pragma once
/// The information a view gives about a voxel (Plan3D Sec. 4.4, Eq. 7):
///   vi = (1 / xi) * vi_i * vi_r
///   vi_i = exp(-beta_i_F * max(gamma - beta_i_T, 0))   incidence angle gamma (deg)
///   vi_r = exp(-beta_r_F * max(beta_r_T - px, 0))      px = f * voxel_size / distance
///
/// NOTE: the paper prints max(px - beta_r_T, 0), which would penalise close views, against its
/// own text (close-up views are favoured) and against the authors' prototype (factor 1 once a
/// voxel spans enough of the sensor, decaying below). We use max(beta_r_T - px, 0): full
/// information while a voxel spans at least beta_r_T = 6 px (11.5 m away at f = 345 px and
/// 0.2 m voxels), decaying farther out.

#include <cmath>
#include <string>

#include "core/camera.hpp"
#include "core/fields.hpp"

namespace plan3d {

struct InfoParams {
  // Plan3D Sec. 4.4 defaults.
  static constexpr double kDefaultIncidenceThreshold_deg = 25.0;
  static constexpr double kDefaultIncidenceFalloff_per_deg = 1.0 / 25.0;
  static constexpr double kDefaultResolutionThreshold_px = 6.0;
  static constexpr double kDefaultResolutionFalloff_per_px = 1.0 / 3.0;
  // About three good views saturate a voxel: the authors' prototype scales each view by 1/3.
  static constexpr double kDefaultDiscount = 3.0;
  // The crease rule: where the mesh and the voxel disagree by this much along a ray, the normal
  // is not trusted and vi_i = kDefaultCreaseFactor. NOTE: the mesh is searched from the crease
  // distance before the voxel on: a mesh surface nearer than that would lie in known free space.
  static constexpr double kDefaultCreaseDistance_m = 0.5;
  static constexpr double kDefaultCreaseFactor = 0.2;
  // Unknown voxels on the free boundary (a frontier) have no surface of their own. How a ray that
  // meets one is scored (issue 18 part 5):
  //   occupied: as an occupied voxel (mesh normal, crease rule). Under an overhang no mesh
  //             surface explains them, so they get the crease factor and a few glances into the
  //             unknown saturate them.
  //   fixed:    unknown_factor for every ray, whatever its incidence.
  //   crease:   a mesh surface within the crease distance gives its normal, as for an occupied
  //             voxel; where none explains the voxel, unknown_factor instead of the crease factor.
  //   frontier: a mesh surface within the crease distance gives its normal, as for an occupied
  //             voxel; where none explains the voxel, unknown_factor x vi_i at the frontier's own
  //             normal (towards its free neighbours): the unseen surface is taken to face the
  //             free space it borders, so looking straight into the unknown is worth most.
  enum class UnknownRule { kOccupied, kFixed, kCrease, kFrontier };
  // crease by default: it fixes the canopy and ties everywhere else (docs/RESULTS.md, part 5);
  // fixed fixes it too but lost GeoRes precision on one more seed, frontier fixes the porch but
  // loses the canopy's gain.
  static constexpr UnknownRule kDefaultUnknownRule = UnknownRule::kCrease;
  static constexpr double kDefaultUnknownFactor = 1.0;
  // Rays stop here (distance to the voxel centre); at 60 m vi_r is already down to 0.2.
  static constexpr double kDefaultMaxRange_m = 60.0;
  // Matchability works on coarse cells of this many voxels per side (0.8 m at 0.2 m voxels).
  static constexpr int kDefaultCoarseFactor = 4;

  double incidence_threshold_deg = kDefaultIncidenceThreshold_deg;   ///< beta_i_T
  double incidence_falloff_per_deg = kDefaultIncidenceFalloff_per_deg;  ///< beta_i_F
  double resolution_threshold_px = kDefaultResolutionThreshold_px;   ///< beta_r_T
  double resolution_falloff_per_px = kDefaultResolutionFalloff_per_px;  ///< beta_r_F
  double discount = kDefaultDiscount;  ///< xi
  double crease_distance_m = kDefaultCreaseDistance_m;
  double crease_factor = kDefaultCreaseFactor;
  UnknownRule unknown_rule = kDefaultUnknownRule;
  double unknown_factor = kDefaultUnknownFactor;  ///< rules fixed, crease and frontier
  double max_range_m = kDefaultMaxRange_m;
  int coarse_factor = kDefaultCoarseFactor;
  CameraIntrinsics camera;  ///< one ray per pixel: the flight camera (set by the pipeline, not a field)

  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"incidence_threshold_deg", "incidence-threshold", "beta_i_T: full information up to this incidence (deg)"},
      incidence_threshold_deg);
    v(Field{"incidence_falloff_per_deg", "incidence-falloff", "beta_i_F: information decay per degree past it"},
      incidence_falloff_per_deg);
    v(Field{"resolution_threshold_px", "resolution-threshold",
            "beta_r_T: full information while a voxel spans this many pixels"},
      resolution_threshold_px);
    v(Field{"resolution_falloff_per_px", "resolution-falloff", "beta_r_F: information decay per pixel below it"},
      resolution_falloff_per_px);
    v(Field{"discount", "discount", "xi: views that saturate a voxel"}, discount);
    v(Field{"crease_distance_m", "crease-distance", "crease rule: mesh and voxel this far apart (m)"},
      crease_distance_m);
    v(Field{"crease_factor", "crease-factor", "crease rule: the incidence factor there"}, crease_factor);
    v(Field{"unknown_rule", "unknown-rule",
            "rays meeting unknown frontier voxels: occupied (mesh normal, crease rule), fixed (the unknown factor), "
            "crease (the unknown factor where no mesh explains them), frontier (the unknown factor x incidence at "
            "the frontier there)"},
      unknown_rule);
    v(Field{"unknown_factor", "unknown-factor", "unknown frontier voxels' factor for rules fixed, crease and frontier, in [0, 1]"},
      unknown_factor);
    v(Field{"max_range_m", "scoring-range", "scoring rays stop here (m)"}, max_range_m);
    v(Field{"coarse_factor", "", "matchability cells: voxels per side"}, coarse_factor);
  }

  /// Whether the rule scores unknown voxels apart only in the crease case (crease, frontier).
  bool unknownApartInCrease() const {
    return unknown_rule == UnknownRule::kCrease || unknown_rule == UnknownRule::kFrontier;
  }
  /// vi_i for an incidence angle (deg) between the viewing ray and the surface normal.
  double incidenceFactor(double gamma_deg) const {
    return std::exp(-incidence_falloff_per_deg * std::max(gamma_deg - incidence_threshold_deg, 0.0));
  }
  /// vi_r for a voxel of `voxel_size_m` seen from `distance_m` (focal length: the camera's fx).
  double resolutionFactor(double distance_m, double voxel_size_m) const {
    const double px = camera.fx_px * voxel_size_m / distance_m;
    return std::exp(-resolution_falloff_per_px * std::max(resolution_threshold_px - px, 0.0));
  }
};

template <>
struct EnumNames<InfoParams::UnknownRule> {
  static constexpr std::array<std::pair<InfoParams::UnknownRule, const char*>, 4> values{
      {{InfoParams::UnknownRule::kOccupied, "occupied"},
       {InfoParams::UnknownRule::kFixed, "fixed"},
       {InfoParams::UnknownRule::kCrease, "crease"},
       {InfoParams::UnknownRule::kFrontier, "frontier"}}};
};

}  // namespace plan3d
