#pragma once
/// Checks of OctoMap's serialised tree data before OctoMap reads it. OctoMap's readers trust their
/// input: a truncated or hostile stream makes them read past the data (the children byte of a
/// failed read is uninitialised) and recurse without bound. These walk the data without building
/// anything and throw InputError naming `field` instead. Used for .ot / .bt files and for octomap
/// messages alike.

#include <cstddef>
#include <cstdint>
#include <string>

namespace plan3d {

/// The tree depth of every OctoMap tree (16-bit keys): nodes at this depth are voxels, leaves.
constexpr unsigned kOctreeDepth = 16;

/// Full form (.ot data, OcTreeBaseImpl::writeData): each node depth first as its payload (a float
/// log-odds first, then `payload_bytes - 4` more bytes, e.g. ObservedNode's count), one byte whose
/// bit i says child i exists, then those children. Checks that every node fits the data and the
/// tree depth, every log-odds is finite and the data ends with the last node. Returns the node count.
size_t checkOctreeFullData(const uint8_t* data, size_t size, size_t payload_bytes, const std::string& field);

/// Binary form (.bt data, OcTree::writeBinaryData): 2 bytes per inner node (2 bits per child, 11 =
/// has children), then the children's subtrees in order. Checks that it fits the data and the tree
/// depth and ends with the last node.
void checkOctreeBinaryData(const uint8_t* data, size_t size, const std::string& field);

}  // namespace plan3d
