#include "planning/objective.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"

namespace plan3d {

void ObjectiveParams::check() const {
  if (model != "paper" && model != "uncertainty" && model != "best-views")
    throw InputError("objective", model, "must be paper, uncertainty or best-views");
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
  if (params.model == "best-views") {
    best_views_ = static_cast<int>(std::lround(discount));
    if (std::abs(discount - static_cast<float>(best_views_)) > 1e-4f || best_views_ < 1 || best_views_ > 4)
      throw InputError("discount", toText(discount), "must be 1, 2, 3 or 4 with --objective best-views");
  }
  caps_.resize(graph.voxel_centers_m.size());
  for (size_t i = 0; i < caps_.size(); ++i) {
    double cap = 1.0;
    if (params.model == "uncertainty" && i < graph.voxel_observations.size())
      cap = 1.0 / (1.0 + graph.voxel_observations[i] / params.uncertainty_scale);
    caps_[i] = static_cast<uint32_t>(std::lround(cap * unit_));
  }
}

namespace {

// Inserts q into the k best factors packed in `packed` (best in the lowest byte).
uint32_t insertBest(uint32_t packed, uint32_t q, int k) {
  uint32_t out = 0;
  int n = 0;
  bool placed = false;
  for (int i = 0; i < k && n < k; ++i) {
    const uint32_t b = (packed >> (8 * i)) & 0xFF;
    if (!placed && q > b) {
      out |= q << (8 * n++);
      placed = true;
      if (n == k) break;
    }
    out |= b << (8 * n++);
  }
  return out;
}

}  // namespace

uint32_t Objective::voxelUnits(uint32_t total) const {
  if (best_views_ == 0) return total;
  return (total & 0xFF) + ((total >> 8) & 0xFF) + ((total >> 16) & 0xFF) + (total >> 24);
}

uint64_t Objective::gainUnits(uint32_t v, const Coverage& c) const {
  ++evaluations_;
  uint64_t g = 0;
  if (best_views_ > 0) {
    // The new factor replaces the k-th best where it is better (the cap is the k best at 255).
    const int shift = 8 * (best_views_ - 1);
    graph_.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t q) {
      const uint32_t kth = (c[id] >> shift) & 0xFF;
      if (q > kth) g += q - kth;
    });
    return g;
  }
  graph_.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t q) {
    const uint32_t t = c[id], cap = caps_[id];
    if (t < cap) g += std::min(cap, t + q) - t;
  });
  return g;
}

void Objective::add(uint32_t v, Coverage& c) const { addObservations(graph_.observations[v], c); }

void Objective::addObservations(const ViewObservations& o, Coverage& c) const {
  if (best_views_ > 0) {
    o.forEachVoxelQ([&](uint32_t id, uint32_t q) { c[id] = insertBest(c[id], q, best_views_); });
    return;
  }
  o.forEachVoxelQ([&](uint32_t id, uint32_t q) {
    // Saturating: totals beyond the cap never matter, and this keeps them from overflowing.
    c[id] = std::min<uint32_t>(c[id] + q, 1u << 30);
  });
}

uint64_t Objective::valueUnits(const Coverage& c) const {
  uint64_t sum = 0;
  for (size_t i = 0; i < c.size(); ++i) sum += std::min(voxelUnits(c[i]), caps_[i]);
  return sum;
}

double Objective::value(const Coverage& c) const { return unitsToInformation(valueUnits(c) - base_units_); }

void Objective::setGained(const std::vector<ViewObservations>& flown) {
  Coverage base(caps_.size(), 0);
  for (const ViewObservations& o : flown) {
    o.forEachVoxelQ([&](uint32_t id, uint32_t) {
      if (id >= base.size()) throw std::logic_error("Objective::setGained: a voxel id beyond the surface");
    });
    addObservations(o, base);
  }
  base_units_ = valueUnits(base);
  base_ = flown.empty() ? Coverage() : std::move(base);
  if (flown.empty()) base_units_ = 0;
}

uint64_t Objective::removalLossUnits(const uint32_t* views, size_t n, const Coverage& all) const {
  uint64_t loss = 0;
  if (best_views_ > 0) {
    const int shift = 8 * (best_views_ - 1);
    for (size_t k = 0; k < n; ++k)
      graph_.observations[views[k]].forEachVoxelQ([&](uint32_t id, uint32_t q) {
        if (q >= ((all[id] >> shift) & 0xFF)) loss += q;
      });
    return loss;
  }
  Coverage without = all;
  for (size_t k = 0; k < n; ++k)
    graph_.observations[views[k]].forEachVoxelQ([&](uint32_t id, uint32_t q) {
      const uint32_t cap = caps_[id], t = without[id], after = t - std::min(t, q);
      loss += std::min(cap, t) - std::min(cap, after);
      without[id] = after;
    });
  return loss;
}

CoverageIndex Objective::indexViews(const std::vector<uint32_t>& views) const {
  std::vector<uint32_t> unique = views;
  std::sort(unique.begin(), unique.end());
  unique.erase(std::unique(unique.begin(), unique.end()), unique.end());
  CoverageIndex index;
  index.offsets_.assign(caps_.size() + 1, 0);
  for (uint32_t v : unique) graph_.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t) { ++index.offsets_[id + 1]; });
  for (size_t i = 1; i < index.offsets_.size(); ++i) index.offsets_[i] += index.offsets_[i - 1];
  index.views_.resize(index.offsets_.back());
  index.q_.resize(index.offsets_.back());
  std::vector<uint32_t> next(index.offsets_.begin(), index.offsets_.end() - 1);
  for (uint32_t v : unique) {
    graph_.observations[v].forEachVoxelQ([&](uint32_t id, uint32_t q) {
      index.views_[next[id]] = v;
      index.q_[next[id]++] = static_cast<uint8_t>(q);
    });
  }
  return index;
}

void Objective::removeViews(const CoverageIndex& index, const uint32_t* removed, size_t n, Coverage& c) const {
  auto is_removed = [&](uint32_t v) { return std::find(removed, removed + n, v) != removed + n; };
  for (size_t r = 0; r < n; ++r) {
    graph_.observations[removed[r]].forEachVoxelQ([&](uint32_t id, uint32_t) {
      // The voxel again from what it starts from and the views that stay (a voxel several
      // removed views observe is recomputed each time, to the same value).
      uint32_t total = base_.empty() ? 0 : base_[id];
      for (uint32_t e = index.offsets_[id]; e < index.offsets_[id + 1]; ++e) {
        if (is_removed(index.views_[e])) continue;
        const uint32_t q = index.q_[e];
        total = best_views_ > 0 ? insertBest(total, q, best_views_) : std::min<uint32_t>(total + q, 1u << 30);
      }
      c[id] = total;
    });
  }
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
  return unitsToInformation(sum - base_units_);
}

}  // namespace plan3d
