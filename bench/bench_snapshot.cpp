// Mapping-service snapshot benchmark (issue 17): what a snapshot of the house map costs, and
// which part of it is on the integration loop. The map of the 20 initial images of builtin:house
// (600x450, 0.2 m, as `plan3d map` makes it, or a given .ot), encoded in memory (on the loop: the
// consistent copy), written, fsynced and renamed into place (beside the loop), read back and
// checked (at a restart); beside them the time one of its images takes to integrate.
//
//   build/bin/bench_snapshot [--map FILE.ot] [--runs N] [--dir DIR] > docs/results/dds/snapshot.txt
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/files.hpp"
#include "core/timer.hpp"
#include "mapping/occupancy_map.hpp"
#include "pipeline/job.hpp"
#include "services/map_snapshot.hpp"

using namespace plan3d;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  std::string map_file, dir = "build/bench_out/snapshot";
  int runs = 5;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--map")) map_file = argv[i + 1];
    if (!std::strcmp(argv[i], "--runs")) runs = std::max(1, std::atoi(argv[i + 1]));
    if (!std::strcmp(argv[i], "--dir")) dir = argv[i + 1];
  }
  std::string load;
  std::getline(std::ifstream("/proc/loadavg"), load);
  std::printf("bench_snapshot: %u hardware threads, load average %s\n", std::thread::hardware_concurrency(),
              load.substr(0, load.find(' ')).c_str());
  const MapParams params;
  OccupancyMap map(params);
  double image_s = 0;
  if (!map_file.empty()) {
    map = OccupancyMap::load(map_file, params);
    std::printf("map %s\n", map_file.c_str());
  } else {
    const InitialScan scan = runInitialScan(loadJob(SiteOptions{}), ScanOptions{});
    Stopwatch w;
    for (const PosedDepth& im : scan.images) map.integrate(im);
    image_s = w.seconds() / static_cast<double>(scan.images.size());
    std::printf("map of builtin:house: %zu initial images 600x450, integrated in %.3f s per image\n",
                scan.images.size(), image_s);
  }
  std::printf("map: %zu nodes, %zu scans, resolution %.2f m\n", map.tree().size(), map.scans(), map.resolution());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/house.snapshot";
  std::vector<double> clone, octomaps, encode, write, read;
  std::string buffer;  // kept from run to run, as the service keeps it
  for (int r = 0; r <= runs; ++r) {
    Stopwatch w;
    const OccupancyMap copy = map.clone();
    clone.push_back(w.seconds());
    w.reset();
    {
      std::ostringstream s;  // OctoMap's own node writer: three stream calls per node
      map.tree().octomap::OcTreeBaseImpl<ObservedNode, octomap::AbstractOccupancyOcTree>::writeData(s);
    }
    octomaps.push_back(w.seconds());
    w.reset();
    services::encodeMapSnapshot(map, {1, 0}, {1, 0}, &buffer);
    encode.push_back(w.seconds());
    w.reset();
    writeFileDurably(path, buffer, "snapshot");
    write.push_back(w.seconds());
    w.reset();
    const services::MapSnapshot back = services::readMapSnapshot(path, params);
    read.push_back(w.seconds());
    if (back.map.tree().size() != map.tree().size()) {
      std::fprintf(stderr, "read back %zu nodes, not %zu\n", back.map.tree().size(), map.tree().size());
      return 1;
    }
  }
  const double first_encode = encode.front();
  encode.erase(encode.begin());  // the others reuse the buffer
  std::printf("snapshot: %zu bytes (%.1f MB); medians of %d runs:\n", buffer.size(), buffer.size() / 1e6, runs + 1);
  std::printf("  deep copy of the map (OccupancyMap::clone), for comparison: %.3f s\n", median(clone));
  std::printf("  OctoMap's own node writer into a string stream, for comparison: %.3f s\n", median(octomaps));
  std::printf("  encode in memory (on the integration loop): %.3f s (the first, into a fresh buffer: %.3f s)\n",
              median(encode), first_encode);
  std::printf("  write + fsync + rename + fsync folder (beside the loop): %.3f s\n", median(write));
  std::printf("  read back and check (at a restart): %.3f s\n", median(read));
  if (image_s > 0)
    std::printf("  encode / one image's integration: %.1f%%\n", 100.0 * median(encode) / image_s);
  std::filesystem::remove(path);
  return 0;
}
