#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/colmap.hpp"
#include "mapping/occupancy_map.hpp"
#include "scene/capture.hpp"
#include "scene/scene.hpp"

using namespace plan3d;
namespace fs = std::filesystem;

namespace {

std::string freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / "plan3d_test_colmap" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<PosedDepth> smallCapture() {
  const Scene scene = loadScene("builtin:house");
  const MeshRaycaster rc(scene.mesh);
  CirclePattern p = CirclePattern::defaultFor(scene.roi.bounds(), 0);
  p.views = 3;
  return simulateCapture(rc, CameraIntrinsics::make(150, 112, 86.25), circleViews(scene.roi.bounds(), 0, p));
}

OccupancyMap mapOf(const std::vector<PosedDepth>& images) {
  MapParams params;
  params.max_range_m = 40;
  OccupancyMap m(params);
  for (const PosedDepth& im : images) m.integrate(im);
  return m;
}

size_t stateMismatches(const OccupancyMap& a, const OccupancyMap& b) {
  size_t bad = 0;
  for (auto it = a.tree().begin_leafs(), end = a.tree().end_leafs(); it != end; ++it) {
    const ObservedNode* n = b.tree().search(it.getKey(), it.getDepth());
    if (!n || n->getLogOdds() != it->getLogOdds()) ++bad;
  }
  return bad;
}

}  // namespace

TEST_CASE("a simulated capture written as a COLMAP workspace reads back to the same map", "[io]") {
  const auto images = smallCapture();
  const OccupancyMap direct = mapOf(images);
  for (bool binary : {true, false}) {
    INFO((binary ? "binary" : "text"));
    const std::string dir = freshDir(binary ? "bin" : "txt");
    writeColmapWorkspace(dir, images, binary);
    CHECK(fs::exists(dir + (binary ? "/sparse/images.bin" : "/sparse/images.txt")));
    const ColmapWorkspace ws = readColmapWorkspace(dir);
    REQUIRE(ws.images.size() == images.size());
    CHECK(ws.skipped.empty());
    for (size_t i = 0; i < images.size(); ++i) {
      CHECK(ws.images[i].depth.depth_m == images[i].depth.depth_m);
      CHECK(ws.images[i].intrinsics.fx_px == images[i].intrinsics.fx_px);
      CHECK(ws.images[i].world_from_camera.isApprox(images[i].world_from_camera, 1e-12));
    }
    const OccupancyMap back = mapOf(ws.images);
    CHECK(stateMismatches(direct, back) == 0);
    CHECK(stateMismatches(back, direct) == 0);
  }
}

TEST_CASE("COLMAP depth maps: header, row-major data, missing depth as 0", "[io]") {
  const std::string dir = freshDir("depth");
  DepthImage d(3, 2);
  d.at(0, 0) = 1;
  d.at(2, 1) = 7.5f;
  writeColmapDepthMap(dir + "/d.bin", d);
  std::ifstream in(dir + "/d.bin", std::ios::binary);
  std::string header(6, '\0');
  in.read(&header[0], 6);
  CHECK(header == "3&2&1&");
  float values[6];
  in.read(reinterpret_cast<char*>(values), sizeof(values));
  CHECK(values[0] == 1.0f);
  CHECK(values[5] == 7.5f);  // row 1, column 2
  CHECK(readColmapDepthMap(dir + "/d.bin").depth_m == d.depth_m);
  // Depth maps smaller than the camera (image_undistorter --max_image_size) rescale intrinsics.
  const auto images = smallCapture();
  const std::string ws_dir = freshDir("scaled");
  writeColmapWorkspace(ws_dir, {images[0]}, true);
  DepthImage half(75, 56);
  writeColmapDepthMap(ws_dir + "/stereo/depth_maps/view_0000.png.geometric.bin", half);
  const ColmapWorkspace ws = readColmapWorkspace(ws_dir);
  CHECK(ws.images[0].intrinsics.fx_px == Approx(86.25 / 2));
  CHECK(ws.images[0].intrinsics.width_px == 75);
}

TEST_CASE("malformed COLMAP workspaces are clear errors naming the file", "[io]") {
  const auto images = smallCapture();
  const std::string dir = freshDir("broken");
  writeColmapWorkspace(dir, images, true);
  const std::string cams = dir + "/sparse/cameras.bin";
  fs::resize_file(cams, fs::file_size(cams) - 5);  // truncated
  CHECK_THROWS_WITH(readColmapWorkspace(dir), Catch::Contains("cameras.bin") && Catch::Contains("truncated"));

  const std::string d2 = freshDir("bad_depth");
  writeColmapWorkspace(d2, images, false);
  std::ofstream(d2 + "/stereo/depth_maps/view_0001.png.geometric.bin") << "150&112&1&short";
  CHECK_THROWS_WITH(readColmapWorkspace(d2), Catch::Contains("view_0001.png.geometric.bin") &&
                                                 Catch::Contains("data bytes"));
  std::ofstream(d2 + "/stereo/depth_maps/view_0001.png.geometric.bin") << "no header at all";
  CHECK_THROWS_WITH(readColmapWorkspace(d2), Catch::Contains("not a COLMAP array"));

  const std::string d3 = freshDir("bad_camera");
  writeColmapWorkspace(d3, images, false);
  std::ofstream(d3 + "/sparse/images.txt") << "1 1 0 0 0 0 0 0 9 view_0000.png\n\n";
  CHECK_THROWS_WITH(readColmapWorkspace(d3), Catch::Contains("camera_id") && Catch::Contains("9"));
  std::ofstream(d3 + "/sparse/cameras.txt") << "1 OPENCV 150 112 86 86 75 56 0.1 0 0 0\n";
  std::ofstream(d3 + "/sparse/images.txt") << "1 1 0 0 0 0 0 0 1 view_0000.png\n\n";
  CHECK_THROWS_WITH(readColmapWorkspace(d3), Catch::Contains("image_undistorter"));
  std::ofstream(d3 + "/sparse/cameras.txt") << "1 PINHOLE 150 112 86\n";
  CHECK_THROWS_WITH(readColmapWorkspace(d3), Catch::Contains("cameras.txt") && Catch::Contains("needs 4"));

  CHECK_THROWS_WITH(readColmapWorkspace(freshDir("empty")), Catch::Contains("sparse"));
  CHECK_THROWS_WITH(readColmapWorkspace("/nonexistent/ws"), Catch::Contains("no such folder"));
}
