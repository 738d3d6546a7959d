#pragma once
/// The planning objective (Plan3D Sec. 4.1-4.2, Eq. 2-6):
///   VI(voxel, VP) = min(cap, sum of vi over the path's views)     (Eq. 4, cap = 1)
///   I(VP) = sum over the ROI voxels of VI(voxel, VP)                (Eq. 2)
///   gain(v | VP) = I(VP + v) - I(VP)                                (Eq. 5-6)
/// Monotone and submodular.
///
/// "best-views" (ours, the default): VI(voxel, VP) = the mean of the voxel's xi best factors
/// vi_i * vi_r over the path's views (= Eq. 4 while at most xi views see it). Quantity no longer
/// stands in for quality: thirty distant views of a wall (factor 0.1 each) give it 0.1, not 1, as
/// multi-view stereo gives it a noisy point, not a precise one. The sum of the k largest weights
/// of a set is a weighted matroid rank: monotone and submodular, so lazy evaluation holds.
///
/// NOTE: totals are kept in integer units of 1 / (255 * discount) (the quantisation of the stored
/// observations), so gains are exact: lazy and plain evaluation agree bit for bit, and a gain
/// never grows as the path grows (the premise of lazy evaluation) even by a rounding error.

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "motion/graph.hpp"

namespace plan3d {

struct ObjectiveParams {
  /// "paper": every voxel saturates at 1. "uncertainty": a voxel the initial scan observed n
  /// times saturates at 1 / (1 + n / uncertainty_scale): what was seen often matters less.
  /// "best-views" (the default): a voxel is worth the mean of its xi best view factors (xi an
  /// integer, 1-4). docs/RESULTS.md compares it with "paper": ours reconstructs better with it on
  /// every scene measured.
  std::string model = "best-views";
  double uncertainty_scale = 5.0;
  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"model", "objective",
            "best-views (a voxel is worth the mean of its xi best views) | paper (Eq. 4: min(1, sum)) | "
            "uncertainty (Eq. 4, caps from observation counts)"},
      model);
    v(Field{"uncertainty_scale", "", "uncertainty: observations that halve a voxel's cap"}, uncertainty_scale);
  }
};

/// Per voxel, in integer units: the total of a set of views; with "best-views" the xi best
/// factors q (1-255), one byte each, best in the lowest byte.
using Coverage = std::vector<uint32_t>;

/// Which of a set of views gives each voxel what factor: lets local search take a few views out
/// of the set's coverage without adding all the others again (Objective::indexViews, removeViews).
class CoverageIndex {
  friend class Objective;
  std::vector<uint32_t> offsets_;  // per voxel, its entries [offsets_[id], offsets_[id + 1])
  std::vector<uint32_t> views_;
  std::vector<uint8_t> q_;
};

/// Thread safe (const); counts its gain evaluations.
class Objective {
 public:
  Objective(const ViewpointGraph& graph, const ObjectiveParams& params = {});
  size_t voxelCount() const { return caps_.size(); }
  size_t viewCount() const { return graph_.nodeCount(); }
  /// What a path starts from: nothing, or what the views already flown gained (setGained).
  Coverage emptyCoverage() const { return base_.empty() ? Coverage(caps_.size(), 0) : base_; }
  /// Counts these views' information as already gained (the views flown before a re-plan): every
  /// coverage starts from theirs, so gains are what a view adds on top, and value() and maximum()
  /// count only what comes on top of them. Call before planning.
  void setGained(const std::vector<ViewObservations>& flown);

  /// Exact gain of adding view v, in integer units (value() scale: unitsToInformation).
  uint64_t gainUnits(uint32_t v, const Coverage& coverage) const;
  double gain(uint32_t v, const Coverage& coverage) const { return unitsToInformation(gainUnits(v, coverage)); }
  void add(uint32_t v, Coverage& coverage) const;
  double value(const Coverage& coverage) const;
  /// What removing views[0, n) from the set whose coverage is `all` loses, in units: exact for
  /// totals; with "best-views" an estimate (a factor counts where it is among the best). For
  /// ranking local-search moves, not for their acceptance.
  uint64_t removalLossUnits(const uint32_t* views, size_t n, const Coverage& all) const;
  /// The index of a set of views (duplicates count once).
  CoverageIndex indexViews(const std::vector<uint32_t>& views) const;
  /// `c` is the coverage of the index's views; afterwards it is theirs without `removed` (n views
  /// of the index, few): only the voxels those observe are recomputed. Equal to adding the rest.
  void removeViews(const CoverageIndex& index, const uint32_t* removed, size_t n, Coverage& c) const;
  /// I(VP) of a set of views (duplicates count once).
  double evaluate(const std::vector<uint32_t>& views) const;
  /// Number of ROI voxels with any information in `coverage`.
  size_t observedVoxels(const Coverage& coverage) const;
  /// The largest possible objective: every observable voxel saturated.
  double maximum() const;
  double unitsToInformation(uint64_t units) const { return static_cast<double>(units) / unit_; }
  /// "best-views": xi, the views a voxel's value is the mean of; 0 for totals (Eq. 4).
  int bestViews() const { return best_views_; }
  /// A voxel's saturation level, in units.
  uint32_t capUnits(uint32_t voxel) const { return caps_[voxel]; }
  /// One voxel's share of value(coverage) (before the flown views' share is taken off).
  double voxelValue(uint32_t voxel, const Coverage& coverage) const {
    return unitsToInformation(std::min(voxelUnits(coverage[voxel]), caps_[voxel]));
  }

  size_t evaluations() const { return evaluations_.load(); }
  void resetEvaluations() const { evaluations_ = 0; }
  const ViewpointGraph& graph() const { return graph_; }

 private:
  uint32_t voxelUnits(uint32_t total) const;  // a voxel's value (before its cap), in units
  void addObservations(const ViewObservations& o, Coverage& c) const;
  uint64_t valueUnits(const Coverage& c) const;

  const ViewpointGraph& graph_;
  int best_views_ = 0;          // "best-views": xi; 0: totals
  std::vector<uint32_t> caps_;  // per voxel, in units
  double unit_;                 // units per unit of information: 255 * discount
  mutable std::atomic<size_t> evaluations_{0};
  Coverage base_;            // what the flown views gained (empty: nothing)
  uint64_t base_units_ = 0;  // its value
};

}  // namespace plan3d
