#include "scoring/observations.hpp"

#include <cmath>
#include <stdexcept>

namespace plan3d {
namespace {

void writeVarint(std::vector<uint8_t>& out, uint32_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}

// Decodes a delta-varint stream; returns false if it is malformed or not strictly increasing.
bool decodeDeltas(const std::vector<uint8_t>& data, bool with_payload, std::vector<uint32_t>* values) {
  size_t i = 0;
  uint64_t current = 0;
  bool first = true;
  while (i < data.size()) {
    uint64_t delta = 0;
    int shift = 0;
    while (true) {
      if (i >= data.size() || shift > 28) return false;
      const uint8_t b = data[i++];
      delta |= static_cast<uint64_t>(b & 0x7F) << shift;
      shift += 7;
      if (!(b & 0x80)) break;
    }
    if (!first && delta == 0) return false;
    current += delta;
    if (current > UINT32_MAX) return false;
    first = false;
    if (values) values->push_back(static_cast<uint32_t>(current));
    if (with_payload) {
      if (i >= data.size() || data[i] == 0) return false;
      ++i;
    }
  }
  return true;
}

}  // namespace

ViewObservations::ViewObservations(const std::vector<std::pair<uint32_t, float>>& voxel_factors,
                                   const std::vector<uint32_t>& coarse_cells, double discount)
    : discount_(static_cast<float>(discount)) {
  voxels_.reserve(voxel_factors.size() * 3);
  uint32_t prev = 0;
  for (const auto& [id, factor] : voxel_factors) {
    writeVarint(voxels_, id - prev);
    voxels_.push_back(quantize(factor));
    prev = id;
  }
  coarse_.reserve(coarse_cells.size() * 2);
  prev = 0;
  for (uint32_t c : coarse_cells) {
    writeVarint(coarse_, c - prev);
    prev = c;
  }
  voxels_.shrink_to_fit();
  coarse_.shrink_to_fit();
  summarize();
}

void ViewObservations::summarize() {
  voxel_count_ = 0;
  total_information_ = 0;
  forEachVoxel([&](uint32_t, float vi) {
    ++voxel_count_;
    total_information_ += vi;
  });
  std::vector<uint32_t> coarse;
  decodeDeltas(coarse_, false, &coarse);
  coarse_count_ = static_cast<uint32_t>(coarse.size());
}

std::vector<uint32_t> ViewObservations::coarseCells() const {
  std::vector<uint32_t> out;
  out.reserve(coarse_count_);
  decodeDeltas(coarse_, false, &out);
  return out;
}

size_t sortedIntersectionSize(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b) {
  size_t i = 0, j = 0, n = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++n;
      ++i;
      ++j;
    }
  }
  return n;
}

size_t ViewObservations::sharedCoarse(const ViewObservations& other) const {
  return sortedIntersectionSize(coarseCells(), other.coarseCells());
}

ViewObservations ViewObservations::fromEncoded(std::vector<uint8_t> voxels, std::vector<uint8_t> coarse,
                                               float discount) {
  if (!decodeDeltas(voxels, true, nullptr)) throw std::runtime_error("malformed voxel observations");
  if (!decodeDeltas(coarse, false, nullptr)) throw std::runtime_error("malformed coarse observations");
  if (!(discount > 0) || !std::isfinite(discount)) throw std::runtime_error("discount must be positive and finite");
  ViewObservations o;
  o.voxels_ = std::move(voxels);
  o.coarse_ = std::move(coarse);
  o.discount_ = discount;
  o.summarize();
  return o;
}

}  // namespace plan3d
