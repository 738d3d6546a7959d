#include "mapping/octree_data.hpp"

#include <cmath>
#include <cstring>
#include <vector>

#include "core/error.hpp"

namespace plan3d {

size_t checkOctreeFullData(const uint8_t* data, size_t size, size_t payload_bytes, const std::string& field) {
  if (payload_bytes < sizeof(float)) throw std::logic_error("checkOctreeFullData: payload without log-odds");
  const size_t node_bytes = payload_bytes + 1;
  size_t pos = 0, nodes = 0;
  // An explicit stack of (depth, children still to read) instead of recursion.
  struct Level {
    unsigned depth;
    unsigned pending;
  };
  std::vector<Level> stack;
  auto readNode = [&](unsigned depth) {
    if (size - pos < node_bytes)
      throw InputError(field, toText(size) + " bytes", "full OcTree data ends inside node " + toText(nodes));
    float value;
    std::memcpy(&value, data + pos, sizeof(value));
    if (!std::isfinite(value)) throw InputError(field, "node " + toText(nodes), "log-odds must be finite");
    const uint8_t children = data[pos + payload_bytes];
    pos += node_bytes;
    ++nodes;
    const unsigned count = static_cast<unsigned>(__builtin_popcount(children));
    if (count && depth >= kOctreeDepth)
      throw InputError(field, "node " + toText(nodes - 1), "has children below the tree's depth");
    if (count) stack.push_back({depth + 1, count});
  };
  readNode(0);
  while (!stack.empty()) {
    if (stack.back().pending == 0) {
      stack.pop_back();
      continue;
    }
    --stack.back().pending;
    readNode(stack.back().depth);
  }
  if (pos != size) throw InputError(field, toText(size) + " bytes", "trailing bytes after the full OcTree's last node");
  return nodes;
}

namespace {
// Recursion is bounded by the tree depth (16).
bool binaryNodeFits(const uint8_t*& p, const uint8_t* end, unsigned depth, std::string* why) {
  if (end - p < 2) {
    *why = "truncated (a node needs 2 bytes, " + toText(end - p) + " left)";
    return false;
  }
  unsigned inner = 0;
  for (int b = 0; b < 2; ++b, ++p)
    for (int i = 0; i < 4; ++i) inner += ((*p >> (2 * i)) & 3u) == 3u;
  if (inner && depth + 1 >= kOctreeDepth) {  // the children of a depth-15 node are voxels: leaves
    *why = "deeper than the tree's 16 levels";
    return false;
  }
  for (unsigned k = 0; k < inner; ++k)
    if (!binaryNodeFits(p, end, depth + 1, why)) return false;
  return true;
}
}  // namespace

void checkOctreeBinaryData(const uint8_t* data, size_t size, const std::string& field) {
  const uint8_t* at = data;
  const uint8_t* end = data + size;
  std::string why;
  if (!at || !binaryNodeFits(at, end, 0, &why))
    throw InputError(field, toText(size) + " bytes", "not OctoMap binary data: " + why);
  if (at != end)
    throw InputError(field, toText(size) + " bytes", "not OctoMap binary data: " + toText(end - at) + " bytes after the tree");
}

}  // namespace plan3d
