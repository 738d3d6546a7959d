#pragma once
#include <string>

namespace plan3d::fuzz {

/// The voxel size of the map seeds (a few hundred nodes); the mapping_snapshot target reads
/// snapshots at it (a snapshot of another resolution is refused before its tree is read).
constexpr double kSeedMapResolution_m = 3.2;

/// Writes the seed corpora DIR/TARGET/*: real outputs of the pipeline on builtin:house (coarse
/// voxels and tiny cameras so that each seed stays a few kilobytes), the deployed site files, and
/// the DDS messages the services exchange about them, as CDR. Throws on failure.
void writeSeeds(const std::string& dir);

}  // namespace plan3d::fuzz
