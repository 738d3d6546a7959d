#include "planning/objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"

namespace plan3d {

void ObjectiveParams::check() const {
  if (cap != "paper" && cap != "uncertainty") throw InputError("objective", cap, "must be paper or uncertainty");
  requirePositive(uncertainty_scale, "objective.uncertainty_scale");
}

Objective::Objective(const ViewpointGraph& graph, const ObjectiveParams& params) : graph_(graph) {
  params.check();
  float discount = 3.0f;
  bool first = true;
  for (const ViewObservations& o : graph.observations) {
    if (o.voxelCount() == 0) continue;
    if (first) {
      discount = o.discount();
      first = false;
    } else if (o.discount() != discount) {
      throw std::logic_error("Objective: all views must share one discount");
    }
  }
  unit_ = 255.0 * static_cast<double>(discount);
  caps_.resize(graph.voxel_centers_m.size());
  for (size_t i = 0; i < caps_.size(); ++i) {
    double cap = 1.0;
    if (params.cap == "uncertainty" && i < graph.voxel_observations.size())
      cap = 1.0 / (1.0 + graph.voxel_observations[i] / params.uncertainty_scale);
    caps_[i] = static_cast<uint32_t>(std::lround(cap * unit_));
  }
}

uint64_t Objective::gainUnits(uint32_t v, const Coverage& c) const {
  ++evaluations_;
  uint64_t g = 0;
  graph_.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t q) {
    const uint32_t t = c[id], cap = caps_[id];
    if (t < cap) g += std::min(cap, t + q) - t;
  });
  return g;
}

void Objective::add(uint32_t v, Coverage& c) const {
  graph_.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t q) {
    // Saturating: totals beyond the cap never matter, and this keeps them from overflowing.
    c[id] = std::min<uint32_t>(c[id] + q, 1u << 30);
  });
}

double Objective::value(const Coverage& c) const {
  uint64_t sum = 0;
  for (size_t i = 0; i < c.size(); ++i) sum += std::min(c[i], caps_[i]);
  return unitsToInformation(sum);
}

double Objective::evaluate(const std::vector<uint32_t>& views) const {
  std::vector<uint32_t> unique = views;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  Coverage c = emptyCoverage();
  for (uint32_t v : unique) add(v, c);
  return value(c);
}

size_t Objective::observedVoxels(const Coverage& c) const {
  return static_cast<size_t>(std::count_if(c.begin(), c.end(), [](uint32_t t) { return t > 0; }));
}

double Objective::maximum() const {
  uint64_t sum = 0;
  for (uint32_t cap : caps_) sum += cap;
  return unitsToInformation(sum);
}

}  // namespace plan3d
