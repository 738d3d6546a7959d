#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "mapping/occupancy_map.hpp"
#include "mapping/voxel_changes.hpp"

#include <iterator>
#include <map>
#include <random>
#include <sstream>

using namespace plan3d;
namespace fs = std::filesystem;

namespace {
OccupancyMap sampleMap() {
  OccupancyMap map;
  for (int k = 0; k < 3; ++k) {
    ScanPoints s;
    s.origins_m.push_back(Eigen::Vector3f(0.05f * k, 0.f, 1.f));
    for (int i = 0; i < 400; ++i) s.points_m.push_back(Eigen::Vector3f(3.f, -2.f + 0.01f * i, 0.5f + 0.002f * i));
    map.integrate(s);
  }
  return map;
}
std::string tempPath(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / "plan3d_test_map_io";
  fs::create_directories(dir);
  return (dir / name).string();
}
}  // namespace

TEST_CASE("maps save to .ot and load back with the same log-odds and counts", "[mapping]") {
  const OccupancyMap map = sampleMap();
  const std::string path = tempPath("map.ot");
  map.save(path);
  CHECK_FALSE(fs::exists(path + ".tmp"));
  const OccupancyMap back = OccupancyMap::load(path);
  CHECK(back.tree().size() == map.tree().size());
  CHECK(back.resolution() == map.resolution());
  size_t leaves = 0;
  for (auto it = map.tree().begin_leafs(), end = map.tree().end_leafs(); it != end; ++it) {
    const ObservedNode* n = back.tree().search(it.getKey(), it.getDepth());
    REQUIRE(n != nullptr);
    CHECK(n->getLogOdds() == it->getLogOdds());
    CHECK(n->observations() == it->observations());
    ++leaves;
  }
  CHECK(leaves > 100);
  // The loaded map keeps integrating with the same sensor model.
  CHECK(back.tree().getClampingThresMax() == Approx(0.97));
  CHECK(back.tree().getOccupancyThres() == Approx(0.25));
}

TEST_CASE("plan3d's .ot node data is OctoMap's, byte for byte, and fileBytes what save writes", "[mapping]") {
  const OccupancyMap map = sampleMap();
  REQUIRE(map.tree().size() > 100);
  std::ostringstream ours, octomaps;
  map.tree().writeData(ours);
  map.tree().octomap::OcTreeBaseImpl<ObservedNode, octomap::AbstractOccupancyOcTree>::writeData(octomaps);
  CHECK(ours.str().size() == 7 * map.tree().size());
  CHECK(ours.str() == octomaps.str());
  const std::string path = tempPath("bytes.ot");
  map.save(path);
  std::ifstream in(path, std::ios::binary);
  const std::string saved((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(map.fileBytes() == saved);
  const OccupancyMap empty;
  std::ostringstream none;
  empty.tree().writeData(none);
  CHECK(none.str().empty());
}

TEST_CASE("plain OctoMap trees (.ot and .bt) load too", "[mapping]") {
  octomap::OcTree plain(0.2);
  configureTree(plain, MapParams());
  octomap::Pointcloud c;
  for (int i = 0; i < 100; ++i) c.push_back(2.0f, -1.0f + 0.02f * i, 0.5f);
  plain.insertPointCloud(c, octomap::point3d(0, 0, 0.5f));
  const std::string ot = tempPath("plain.ot"), bt = tempPath("plain.bt");
  REQUIRE(plain.write(ot));
  octomap::OcTree copy(plain);  // writeBinary turns the tree it writes into maximum likelihood
  REQUIRE(copy.writeBinary(bt));
  const OccupancyMap a = OccupancyMap::load(ot);
  const OccupancyMap b = OccupancyMap::load(bt);
  for (auto it = plain.begin_leafs(), end = plain.end_leafs(); it != end; ++it) {
    CHECK(a.tree().search(it.getKey(), it.getDepth())->getLogOdds() == it->getLogOdds());
    // .bt keeps only free/occupied: states agree.
    CHECK(b.state(it.getKey()) == (it->getOccupancy() >= 0.25 ? VoxelState::kOccupied : VoxelState::kFree));
  }
}

TEST_CASE("missing or malformed map files are clear errors; failed saves leave no file", "[mapping]") {
  CHECK_THROWS_WITH(OccupancyMap::load("/nonexistent/map.ot"), Catch::Contains("/nonexistent/map.ot") &&
                                                                  Catch::Contains("no such file"));
  const std::string junk = tempPath("junk.ot");
  std::ofstream(junk) << "this is not an octree\n";
  CHECK_THROWS_WITH(OccupancyMap::load(junk), Catch::Contains("junk.ot"));
  const OccupancyMap map = sampleMap();
  const std::string blocked = tempPath("a_file");
  std::ofstream(blocked) << "x";
  CHECK_THROWS_AS(map.save(blocked + "/sub/map.ot"), InputError);  // parent is a file
  CHECK_FALSE(fs::exists(blocked + "/sub/map.ot"));
}

TEST_CASE("truncated or hostile map files are errors naming the field, before OctoMap reads them", "[mapping]") {
  const OccupancyMap map = sampleMap();
  const std::string path = tempPath("whole.ot");
  map.save(path);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t data = bytes.find("\ndata\n") + 6;
  REQUIRE(data > 6);
  REQUIRE(OccupancyMap::fromFileBytes(bytes, "whole.ot", false).tree().size() == map.tree().size());
  // OctoMap's reader would go on past the end with an uninitialised children byte.
  for (size_t cut : {data + 3, data + 7, bytes.size() / 2, bytes.size() - 1})
    CHECK_THROWS_WITH(OccupancyMap::fromFileBytes(bytes.substr(0, cut), "cut.ot", false),
                      Catch::Contains("map file data") && Catch::Contains("ends inside node"));
  CHECK_THROWS_WITH(OccupancyMap::fromFileBytes(bytes + "x", "long.ot", false), Catch::Contains("trailing bytes"));
  // A chain of 20 single children: deeper than the 16 levels of a key (OctoMap would build it).
  std::string deep = bytes.substr(0, data);
  for (int i = 0; i < 20; ++i) deep += std::string("\0\0\0\0\1\0\x01", 7);
  CHECK_THROWS_WITH(OccupancyMap::fromFileBytes(deep, "deep.ot", false), Catch::Contains("below the tree's depth"));
  const std::string header = bytes.substr(0, data);
  for (const char* res : {"0", "-0.2", "nan", "0.2x"}) {
    std::string bad = bytes;
    const size_t at = bad.find("res ");
    bad.replace(at, bad.find('\n', at) - at, std::string("res ") + res);
    CHECK_THROWS_WITH(OccupancyMap::fromFileBytes(bad, "res.ot", false),
                      Catch::Contains("map file.res") && Catch::Contains(res));
  }
  std::string color = bytes;
  color.replace(color.find("id ObservedOcTree"), 17, "id ColorOcTree");
  CHECK_THROWS_WITH(OccupancyMap::fromFileBytes(color, "color.ot", false),
                    Catch::Contains("map file.id") && Catch::Contains("ColorOcTree"));
  CHECK_THROWS_AS(OccupancyMap::fromFileBytes(header.substr(0, header.size() - 6), "nodata.ot", false), InputError);
  // .bt: 11 (has children) in every slot, 20 levels deep.
  std::string bt = "# Octomap OcTree binary file\nid OcTree\nsize 1\nres 0.2\ndata\n";
  for (int i = 0; i < 20; ++i) bt += std::string("\xff\xff", 2);
  CHECK_THROWS_WITH(OccupancyMap::fromFileBytes(bt, "deep.bt", true), Catch::Contains("deeper than the tree's 16 levels"));
}

TEST_CASE("voxel change runs round-trip, keep each voxel's last state and reject broken streams", "[mapping]") {
  VoxelChangeSet set;
  std::map<uint64_t, VoxelState> expected;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> coord(32000, 33000);
  for (int i = 0; i < 20000; ++i) {  // random voxels, some twice
    const octomap::OcTreeKey k(coord(rng), coord(rng), coord(rng));
    const VoxelState s = (i % 3) ? VoxelState::kFree : VoxelState::kOccupied;
    set.add(k, s);
    expected[VoxelChangeSet::index(k)] = s;
  }
  for (int x = 100; x < 5100; ++x) {  // and a long run along x, as a frustum of free space gives
    const octomap::OcTreeKey k(x, 7, 9);
    set.add(k, VoxelState::kFree);
    expected[VoxelChangeSet::index(k)] = VoxelState::kFree;
  }
  size_t voxels = 0;
  const std::vector<uint8_t> bytes = set.encode(&voxels);
  CHECK(voxels == expected.size());
  std::map<uint64_t, VoxelState> decoded;
  const size_t n = VoxelChangeSet::decode(bytes.data(), bytes.size(), "runs", [&](const octomap::OcTreeKey& k, VoxelState s) {
    CHECK(decoded.emplace(VoxelChangeSet::index(k), s).second);  // each voxel once
  });
  CHECK(n == expected.size());
  CHECK(decoded == expected);
  // The 5000-voxel run costs a few bytes, not 5000 entries.
  CHECK(bytes.size() < 6 * 20000 + 16);

  // Truncated streams and bad states are errors naming the field.
  for (size_t cut : {bytes.size() - 1, bytes.size() - 2}) {
    try {
      VoxelChangeSet::decode(bytes.data(), cut, "update.runs", [](const auto&, auto) {});
      FAIL("truncated stream accepted");
    } catch (const InputError& e) {
      CHECK(e.field() == "update.runs");
    }
  }
  const std::vector<uint8_t> bad_state = {0, 0, 7};
  CHECK_THROWS_AS(VoxelChangeSet::decode(bad_state.data(), bad_state.size(), "r", [](const auto&, auto) {}), InputError);
  // A huge run in a few bytes is refused before any voxel is visited.
  const std::vector<uint8_t> huge = {0, 0xFF, 0xFF, 0xFF, 0xFF, 0x0F, 1};
  size_t visited = 0;
  CHECK_THROWS_AS(VoxelChangeSet::decode(huge.data(), huge.size(), "r", [&](const auto&, auto) { ++visited; }, 1000000),
                  InputError);
  CHECK(visited == 0);
}
