#pragma once
/// The regular patterns that commercial tools fly (circle, meander, hemisphere), as baselines:
/// sized to the ROI, flown at a safe altitude above everything under them and inside the flight
/// area, and the tour through them that fits the budget.

#include <optional>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/fields.hpp"
#include "planning/problem.hpp"
#include "viewpoints/candidates.hpp"

namespace plan3d {

enum class PatternKind { kCircle, kMeander, kHemisphere };

/// The most views a bench pattern gets from its spacing (benchPatternSizes).
constexpr int kMaxBenchPatternViews = 1000;
/// A pattern's views are joined to this many nearest of them, as it is flown view to view.
constexpr int kPatternNeighbours = 6;

struct PatternOptions {
  int views = 20;
  std::optional<double> radius_m;    ///< circle and hemisphere (from the ROI centre); default scales with the ROI
  std::optional<double> altitude_m;  ///< circle and meander (above the ground); default clears the roof
  std::optional<double> extent_m;    ///< meander: side of the covered square
  /// Height of the lowest pattern view above the top of the ROI: a requested altitude below it is
  /// raised (a pattern is flown over what it looks at, never into it); lower only where the map
  /// knows no free space that high.
  double clearance_m = 5.0;
  /// A view looks at the ROI centre where that is within this distance; farther (a block larger
  /// than the camera's useful range) it looks down towards the centre at 45 deg, as oblique
  /// mapping flights do (steeper where that axis to the centre's height would be longer than this,
  /// straight down if the view is higher). Default: the scoring's range (InfoParams::max_range_m),
  /// what the planner counts a view as seeing.
  std::optional<double> look_within_m;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"views", "pattern-views", "views of a circle/meander/hemisphere"}, views);
    v(Field{"radius_m", "pattern-radius", "circle/hemisphere radius (m)"}, radius_m);
    v(Field{"altitude_m", "pattern-altitude", "circle/meander altitude above ground (m)"}, altitude_m);
    v(Field{"extent_m", "pattern-extent", "meander extent (m)"}, extent_m);
    v(Field{"clearance_m", "pattern-clearance", "patterns fly this far above the highest obstacle under them (m)"},
      clearance_m);
    v(Field{"look_within_m", "pattern-look-within",
            "a pattern view looks at the ROI centre if this close, else down towards it at 45 deg (steeper "
            "to stay within this) (m); default: the scoring range"},
      look_within_m);
  }
};

/// The pattern's desired poses (before they are moved into known free space).
std::vector<ViewPose> patternPoses(PatternKind kind, const Box3& roi, double ground_z_m, const PatternOptions& options);

/// The small and large sizes of a pattern that the bench flies (small: close and low; large: as
/// a cautious pilot would, but no higher above the ROI's top than half of `look_within_m`),
/// named "small circle", "large circle" ... Each has 48 views (hemispheres 60), more where that
/// leaves neighbours farther apart than a quarter of `look_within_m` (up to kMaxBenchPatternViews).
std::vector<std::pair<std::string, PatternOptions>> benchPatternSizes(PatternKind kind, const std::string& name,
                                                                      const Box3& roi, double ground_z_m,
                                                                      double look_within_m);

/// The pattern as it is flown, in pattern order: patternPoses, its horizontal offsets from the ROI
/// centre scaled (all by one factor, so a circle stays a circle) until every view is inside the
/// flight area, lifted so its lowest view is `clearance_m` above the ROI's top (and squeezed below
/// the flight area's ceiling); then each view is moved to the nearest safe position above it,
/// below it (never lower than the drone's box clear of the ROI's top: the map knows free space only
/// as far as the initial scan saw it), or towards the ROI centre (each up to max_walk_m; by default
/// as far as the centre and the ceiling), looking at patternTarget. Views with no safe position
/// are dropped. `look_within_m`: options.look_within_m if given (the caller's default otherwise).
std::vector<ViewPose> flyablePatternPoses(PatternKind kind, const Box3& roi, double ground_z_m,
                                          const PatternOptions& options, const PositionValidator& validator,
                                          double look_within_m, double max_walk_m = 1e9);

/// Where a pattern view at `view_m` looks: `centre_m` if it is within `look_within_m`, else the
/// point towards it at its height seen 45 deg down (steeper where that point is farther than
/// `look_within_m`), or straight down where even that is too far.
Vec3 patternTarget(const Vec3& view_m, const Vec3& centre_m, double look_within_m);

/// The closed tour through the pattern's nodes in pattern order (those of the graph component
/// that holds the most of them), rotated to start at the node nearest `near`; as many views as fit
/// the budget: the whole pattern evenly thinned out if that fits, else the longest stretch of it
/// from the start.
ViewpointPath patternTour(const PlanningProblem& base, const std::vector<uint32_t>& nodes, const Vec3& near,
                          const ViewpointGraph& graph);

}  // namespace plan3d
