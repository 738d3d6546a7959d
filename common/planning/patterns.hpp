#pragma once
/// The regular patterns that commercial tools fly (circle, meander, hemisphere), as baselines:
/// their poses, moved into known free space, and the tour through them that fits the budget.

#include <optional>
#include <string>
#include <vector>

#include "core/camera.hpp"
#include "core/fields.hpp"
#include "planning/problem.hpp"
#include "viewpoints/candidates.hpp"

namespace plan3d {

enum class PatternKind { kCircle, kMeander, kHemisphere };

struct PatternOptions {
  int views = 20;
  std::optional<double> radius_m;    ///< circle and hemisphere (from the ROI centre); default scales with the ROI
  std::optional<double> altitude_m;  ///< circle and meander (above the ground); default clears the roof
  std::optional<double> extent_m;    ///< meander: side of the covered square
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"views", "pattern-views", "views of a circle/meander/hemisphere"}, views);
    v(Field{"radius_m", "pattern-radius", "circle/hemisphere radius (m)"}, radius_m);
    v(Field{"altitude_m", "pattern-altitude", "circle/meander altitude above ground (m)"}, altitude_m);
    v(Field{"extent_m", "pattern-extent", "meander extent (m)"}, extent_m);
  }
};

/// The pattern's desired poses (before they are moved into known free space).
std::vector<ViewPose> patternPoses(PatternKind kind, const Box3& roi, double ground_z_m, const PatternOptions& options);

/// The small and large sizes of a pattern that the bench flies (small: close and low; large: as
/// a cautious pilot would), named "small circle", "large circle" ...
std::vector<std::pair<std::string, PatternOptions>> benchPatternSizes(PatternKind kind, const std::string& name,
                                                                      const Box3& roi, double ground_z_m);

/// Moves a pose into known free space: towards `centre`, in voxel steps, up to max_walk_m; it
/// then looks at the centre from there. nullopt if no valid position is found.
std::optional<ViewPose> intoFreeSpace(const ViewPose& pose, const Vec3& centre, const PositionValidator& validator,
                                      double max_walk_m);

/// The closed tour through the pattern's nodes in pattern order, rotated to start at the node
/// nearest `near`; as many views as fit the budget (evenly thinned out).
ViewpointPath patternTour(const PlanningProblem& base, const std::vector<uint32_t>& nodes, const Vec3& near,
                          const ViewpointGraph& graph);

}  // namespace plan3d
