#pragma once
/// The viewpoint graph file (.bin): versioned binary, little-endian, with a checksum.
///   "P3DGRAPH" | u32 version | counts | views | observations (encoded) | edges | RRT paths |
///   surface voxels (centres, counts) | u64 FNV-1a checksum of everything before it
/// See docs/FORMATS.md.

#include <string>

#include "motion/graph.hpp"

namespace plan3d {

constexpr uint32_t kGraphFileVersion = 1;

/// Writes the graph (whole or not at all). Throws InputError on failure.
void saveGraph(const ViewpointGraph& graph, const std::string& path);
/// Reads a graph written by saveGraph; checks every count, index and the checksum, and throws
/// InputError (field "graph file") naming what is wrong. The result is finalized.
ViewpointGraph loadGraph(const std::string& path);

}  // namespace plan3d
