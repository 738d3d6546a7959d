#pragma once
/// What one candidate view observes, stored compactly: the ROI surface voxels it sees with the
/// information it gives each (Eq. 7), and the coarse cells of everything it sees (for the
/// matchability test, Eq. 8).

#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace plan3d {

/// |a ∩ b| for two sorted lists of unique ids.
size_t sortedIntersectionSize(const std::vector<uint32_t>& a, const std::vector<uint32_t>& b);

/// NOTE: voxel ids are delta-encoded as varints (usually 1-2 bytes) followed by one byte q for the
/// view's factor vi_i * vi_r quantised to q / 255 (vi = q / 255 / discount), so a view costs
/// 2-3 bytes per observed voxel; coarse cells are delta varints too. Immutable; thread safe.
class ViewObservations {
 public:
  ViewObservations() = default;
  /// @param voxel_factors (surface id, vi_i * vi_r in (0, 1]) sorted by id, ids unique
  /// @param coarse_cells  sorted, unique
  /// @param discount      xi: each view gives 1 / xi of its factor
  ViewObservations(const std::vector<std::pair<uint32_t, float>>& voxel_factors,
                   const std::vector<uint32_t>& coarse_cells, double discount);

  size_t voxelCount() const { return voxel_count_; }
  size_t coarseCount() const { return coarse_count_; }
  /// Sum of vi over the observed voxels (this view alone, before the min(1, .) of Eq. 4).
  double totalInformation() const { return total_information_; }
  float discount() const { return discount_; }

  /// Calls f(surface_id, vi) for every observed voxel, in id order.
  template <typename F>
  void forEachVoxel(F&& f) const {
    const uint8_t* p = voxels_.data();
    const uint8_t* end = p + voxels_.size();
    uint32_t id = 0;
    const float scale = 1.0f / (255.0f * discount_);
    while (p < end) {
      id += readVarint(&p);
      f(id, scale * static_cast<float>(*p++));
    }
  }
  /// Calls f(surface_id, q) with the quantised factor q in [1, 255] (vi = q / 255 / discount),
  /// for code that sums information exactly in integers.
  template <typename F>
  void forEachVoxelQ(F&& f) const {
    const uint8_t* p = voxels_.data();
    const uint8_t* end = p + voxels_.size();
    uint32_t id = 0;
    while (p < end) {
      id += readVarint(&p);
      f(id, static_cast<uint32_t>(*p++));
    }
  }
  /// Decoded coarse cells, sorted.
  std::vector<uint32_t> coarseCells() const;
  /// |coarse(this) ∩ coarse(other)|.
  size_t sharedCoarse(const ViewObservations& other) const;

  size_t memoryBytes() const { return voxels_.capacity() + coarse_.capacity() + sizeof(*this); }
  const std::vector<uint8_t>& encodedVoxels() const { return voxels_; }
  const std::vector<uint8_t>& encodedCoarse() const { return coarse_; }
  /// Rebuilds from encoded data (file loading); validates the encoding, throws std::runtime_error.
  static ViewObservations fromEncoded(std::vector<uint8_t> voxels, std::vector<uint8_t> coarse, float discount);
  bool operator==(const ViewObservations& o) const {
    return voxels_ == o.voxels_ && coarse_ == o.coarse_ && discount_ == o.discount_;
  }

  static uint8_t quantize(float factor) {
    const float q = factor * 255.0f + 0.5f;
    return static_cast<uint8_t>(q < 1.0f ? 1.0f : (q > 255.0f ? 255.0f : q));
  }

 private:
  static uint32_t readVarint(const uint8_t** p) {
    uint32_t v = 0;
    int shift = 0;
    uint8_t b;
    do {
      b = *(*p)++;
      v |= static_cast<uint32_t>(b & 0x7F) << shift;
      shift += 7;
    } while (b & 0x80);
    return v;
  }
  void summarize();

  std::vector<uint8_t> voxels_;
  std::vector<uint8_t> coarse_;
  uint32_t voxel_count_ = 0;
  uint32_t coarse_count_ = 0;
  float discount_ = 3.0f;
  double total_information_ = 0;
};

}  // namespace plan3d
