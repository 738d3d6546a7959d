// Geo-registered COLMAP workspaces (model_aligner's ECEF or ENU output, or a similarity transform
// file) land in the site's ENU frame: the same cameras and depths as a workspace in the site frame.
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.hpp"
#include "geo/enu.hpp"
#include "geo_files.hpp"
#include "io/colmap.hpp"
#include "pipeline/job.hpp"
#include "scene/raycaster.hpp"

using namespace plan3d;

namespace {

const GeoOrigin kSite{52.0, 4.37, 45.0};

struct Scan {
  Job job;
  std::vector<PosedDepth> site_frame;  // the truth, in the site's frame
};

const Scan& houseScan() {
  static const Scan s = [] {
    SiteOptions o;
    Scan r{loadJob(o), {}};
    r.job.origin = kSite;
    ScanOptions so;
    so.views = 4;
    so.camera = {80, 60, 46};
    const MeshRaycaster rc(r.job.scene.mesh);
    r.site_frame = simulateCapture(rc, so.camera.intrinsics(), initialPatternViews(r.job, so));
    return r;
  }();
  return s;
}

// Writes the scan as a workspace in the model frame `model_from_site` (a similarity).
std::string writeModel(const std::string& name, const Eigen::Affine3d& model_from_site) {
  const std::string dir = (std::filesystem::temp_directory_path() / "plan3d_test_geo" / name).string();
  std::filesystem::remove_all(dir);
  std::vector<PosedDepth> images = houseScan().site_frame;
  const double s = std::cbrt(model_from_site.linear().determinant());
  for (PosedDepth& im : images) {
    const Eigen::Affine3d m = model_from_site * im.world_from_camera;
    im.world_from_camera.linear() = m.linear() / s;
    im.world_from_camera.translation() = m.translation();
    for (float& d : im.depth.depth_m) d = static_cast<float>(d * s);
  }
  writeColmapWorkspace(dir, images, true);
  return dir;
}

void requireSameScan(const InitialScan& scan) {
  const auto& truth = houseScan().site_frame;
  REQUIRE(scan.images.size() == truth.size());
  for (size_t i = 0; i < truth.size(); ++i) {
    const auto& a = scan.images[i].world_from_camera;
    const auto& b = truth[i].world_from_camera;
    CHECK((a.translation() - b.translation()).norm() < 1e-3);
    CHECK((a.linear() - b.linear()).norm() < 1e-6);
    double worst = 0;
    for (size_t k = 0; k < truth[i].depth.depth_m.size(); ++k)
      worst = std::max(worst, double(std::abs(scan.images[i].depth.depth_m[k] - truth[i].depth.depth_m[k])));
    CHECK(worst < 1e-3);
  }
}

}  // namespace

TEST_CASE("colmap geo: a model aligned to ECEF lands in the site's ENU frame", "[geo][colmap]") {
  const Eigen::Affine3d ecef_from_site(EnuFrame(kSite).enuFromEcef().inverse().matrix());
  ScanOptions o;
  o.colmap_workspace = writeModel("ecef", ecef_from_site);
  o.colmap_frame = "ecef";
  const InitialScan scan = runInitialScan(houseScan().job, o);
  CHECK(scan.source.find("(ecef)") != std::string::npos);
  requireSameScan(scan);
}

TEST_CASE("colmap geo: a model aligned to ENU at another origin", "[geo][colmap]") {
  const GeoOrigin other{52.001, 4.372, 40.0};  // e.g. model_aligner's first GPS fix
  const Eigen::Affine3d other_from_site((EnuFrame(other).enuFromEcef() * EnuFrame(kSite).enuFromEcef().inverse()).matrix());
  ScanOptions o;
  o.colmap_workspace = writeModel("enu", other_from_site);
  o.colmap_frame = "enu";
  o.colmap_enu_origin = "52.001,4.372,40";
  requireSameScan(runInitialScan(houseScan().job, o));
}

TEST_CASE("colmap geo: an unaligned model with a similarity transform file", "[geo][colmap]") {
  // site_from_model: scale 2.5, a rotation about an oblique axis, a translation.
  Eigen::Affine3d site_from_model = Eigen::Affine3d::Identity();
  site_from_model.linear() = 2.5 * Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  site_from_model.translation() = Vec3(12, -7, 3);
  ScanOptions o;
  o.colmap_workspace = writeModel("sim3", site_from_model.inverse());
  std::string m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m += toText(site_from_model.matrix()(r, c)) + (c < 3 ? " " : "\n");
  }
  o.colmap_transform = test::writeTemp("sim3.txt", m + "0 0 0 1\n");
  requireSameScan(runInitialScan(houseScan().job, o));
}

TEST_CASE("colmap geo: bad registration options name the option", "[geo][colmap]") {
  ScanOptions o;
  o.colmap_workspace = "/nonexistent";
  o.colmap_frame = "utm";
  CHECK_THROWS_WITH(o.check(), Catch::Contains("colmap_frame = utm"));
  o.colmap_frame = "ecef";
  CHECK_THROWS_WITH(siteFromColmapModel(o, std::nullopt), Catch::Contains("colmap_frame = ecef") &&
                                                               Catch::Contains("needs the site's origin"));
  o.colmap_frame = "site";
  o.colmap_transform = test::writeTemp("shear.txt", "1 0.5 0 0\n0 1 0 0\n0 0 1 0\n");
  CHECK_THROWS_WITH(siteFromColmapModel(o, kSite), Catch::Contains("is not a similarity"));
  o.colmap_transform = test::writeTemp("short.txt", "1 0 0 0 1 0");
  CHECK_THROWS_WITH(siteFromColmapModel(o, kSite), Catch::Contains("colmap_transform = 6 numbers"));
}
