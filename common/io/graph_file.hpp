#pragma once
/// The viewpoint graph file (.bin): versioned binary, little-endian, with a checksum.
///   "P3DGRAPH" | u32 version | counts | views | observations (encoded) | edges | RRT paths |
///   surface voxels (centres, counts) | u64 FNV-1a checksum of everything before it
/// See docs/FORMATS.md.

#include <cstddef>
#include <cstdint>
#include <string>

#include "motion/graph.hpp"

namespace plan3d {

constexpr uint32_t kGraphFileVersion = 1;

/// Writes the graph (whole or not at all). Throws InputError on failure.
void saveGraph(const ViewpointGraph& graph, const std::string& path);
/// Reads a graph written by saveGraph; checks every count, index and the checksum, and throws
/// InputError (field "graph file") naming what is wrong. The result is finalized.
ViewpointGraph loadGraph(const std::string& path);
/// The same from a file's bytes; `path` is named in errors.
ViewpointGraph graphFromBytes(const std::string& data, const std::string& path);
/// The checksum the file ends with, of its first `n` bytes (FNV-1a, 64 bit).
uint64_t graphFileChecksum(const char* data, size_t n);

}  // namespace plan3d
