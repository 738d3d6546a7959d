#include "mapping/voxel_changes.hpp"

#include <algorithm>

#include "core/error.hpp"

namespace plan3d {

namespace {
void putVarint(std::vector<uint8_t>& out, uint64_t v) {
  while (v >= 0x80) {
    out.push_back(static_cast<uint8_t>(v | 0x80));
    v >>= 7;
  }
  out.push_back(static_cast<uint8_t>(v));
}
bool getVarint(const uint8_t*& p, const uint8_t* end, uint64_t* v) {
  *v = 0;
  for (int shift = 0; shift < 64; shift += 7) {
    if (p == end) return false;
    const uint8_t b = *p++;
    *v |= static_cast<uint64_t>(b & 0x7F) << shift;
    if (!(b & 0x80)) return true;
  }
  return false;
}
constexpr uint64_t kIndexLimit = uint64_t(1) << 48;
}  // namespace

std::vector<uint8_t> VoxelChangeSet::encode(size_t* voxels) {
  // Last state per voxel: stable sort by index keeps the order of adds within a voxel.
  std::stable_sort(entries_.begin(), entries_.end(), [](uint64_t a, uint64_t b) { return (a >> 2) < (b >> 2); });
  std::vector<uint8_t> out;
  size_t count = 0;
  uint64_t prev_end = 0, run_start = 0, run_length = 0;
  uint8_t run_state = 0;
  auto flush = [&] {
    if (!run_length) return;
    putVarint(out, run_start - prev_end);
    putVarint(out, run_length - 1);
    out.push_back(run_state);
    prev_end = run_start + run_length;
  };
  for (size_t i = 0; i < entries_.size(); ++i) {
    const uint64_t idx = entries_[i] >> 2;
    if (i + 1 < entries_.size() && (entries_[i + 1] >> 2) == idx) continue;  // a later change wins
    const uint8_t state = static_cast<uint8_t>(entries_[i] & 3);
    ++count;
    if (run_length && idx == run_start + run_length && state == run_state) {
      ++run_length;
      continue;
    }
    flush();
    run_start = idx;
    run_length = 1;
    run_state = state;
  }
  flush();
  if (voxels) *voxels = count;
  return out;
}

size_t VoxelChangeSet::decode(const uint8_t* data, size_t size, const std::string& field,
                              const std::function<void(const octomap::OcTreeKey&, VoxelState)>& f,
                              uint64_t max_voxels) {
  const uint8_t* p = data;
  const uint8_t* end = data + size;
  uint64_t pos = 0;
  size_t count = 0;
  while (p < end) {
    uint64_t gap = 0, length_minus_1 = 0;
    if (!getVarint(p, end, &gap) || !getVarint(p, end, &length_minus_1) || p == end)
      throw InputError(field, toText(size) + " bytes", "truncated run at byte " + toText(p - data));
    const uint8_t state = *p++;
    if (state > static_cast<uint8_t>(VoxelState::kOccupied))
      throw InputError(field, "state " + toText(int(state)), "must be 0 (unknown), 1 (free) or 2 (occupied)");
    const uint64_t start = pos + gap;
    if (gap >= kIndexLimit || start >= kIndexLimit || length_minus_1 >= kIndexLimit - start)
      throw InputError(field, "run at index " + toText(start), "beyond the 16-bit key range");
    if (length_minus_1 + 1 > max_voxels - count)
      throw InputError(field, toText(count + length_minus_1 + 1) + " voxels", "more than " + toText(max_voxels));
    for (uint64_t i = 0; i <= length_minus_1; ++i) f(key(start + i), static_cast<VoxelState>(state));
    count += length_minus_1 + 1;
    pos = start + length_minus_1 + 1;
  }
  return count;
}

}  // namespace plan3d
