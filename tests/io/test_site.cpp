#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/json_io.hpp"
#include "pipeline/job.hpp"

using namespace plan3d;

TEST_CASE("site files give ROI, no-fly zones and flight space", "[io]") {
  const Json j = Json::parse(R"({
    "roi": {"polygon": [[0,0],[10,0],[10,8],[0,8]], "z_min": 0.2, "z_max": 9},
    "no_fly": [{"box": {"min": [12, -5, 0], "max": [20, 5, 50]}}],
    "flight_space": {"box": {"min": [-30,-30,0], "max": [40,40,40]}, "min_altitude_m": 3}
  })");
  const Site s = siteFromJson(j);
  REQUIRE(s.has_roi);
  CHECK(s.roi.kind == Region::Kind::kPrism);
  CHECK(s.roi.contains(Vec3(5, 4, 1)));
  REQUIRE(s.no_fly.size() == 1);
  CHECK(s.no_fly[0].contains(Vec3(15, 0, 10)));
  CHECK(s.flight_bounds.max_m.z() == 40);
  CHECK(s.min_altitude_m == 3);
  // Round trip through the JSON form.
  CHECK(regionFromJson(toJson(s.roi), "roi").contains(Vec3(5, 4, 1)));
}

TEST_CASE("bad site files name the JSON field and the value", "[io]") {
  CHECK_THROWS_WITH(siteFromJson(Json::parse(R"({"roi": {"box": {"min": [0,0,0], "max": [-1,1,1]}}})")),
                    Catch::Contains("site.roi.box.max.x"));
  CHECK_THROWS_WITH(siteFromJson(Json::parse(R"({"roi": {"box": {"min": [0,0,"x"], "max": [1,1,1]}}})")),
                    Catch::Contains("site.roi.box.min[2]") && Catch::Contains("\"x\""));
  CHECK_THROWS_WITH(siteFromJson(Json::parse(R"({"no_fly": [{"box": {"min": [0,0,0], "max": [1,1,1]}}, {"cube": 1}]})")),
                    Catch::Contains("site.no_fly[1]"));
  CHECK_THROWS_WITH(siteFromJson(Json::parse(R"({"roii": {}})")), Catch::Contains("site.roii"));
  CHECK_THROWS_WITH(siteFromJson(Json::parse(R"({"flight_space": {"min_altitude_m": -2}})")),
                    Catch::Contains("site.flight_space.min_altitude_m"));
  CHECK_THROWS_WITH(siteFromJson(Json::parse(R"({"roi": {"polygon": [[0,0],[1,1]], "z_min": 0, "z_max": 1}})")),
                    Catch::Contains("site.roi.footprint"));
  const std::string path = (std::filesystem::temp_directory_path() / "plan3d_bad_site.json").string();
  std::ofstream(path) << "{ \"roi\": ";
  CHECK_THROWS_WITH(loadSite(path), Catch::Contains("plan3d_bad_site.json") && Catch::Contains("not valid JSON"));
  CHECK_THROWS_WITH(loadSite("/nonexistent/site.json"), Catch::Contains("no such file"));
}

TEST_CASE("a job applies site overrides and checks them", "[io]") {
  SiteOptions o;
  o.roi = Region::fromBox(Box3(Vec3(-2, -2, 0.5), Vec3(2, 2, 5)));
  o.no_fly.push_back(Region::fromBox(Box3(Vec3(10, 10, 0), Vec3(12, 12, 30))));
  o.min_altitude_m = 4;
  const Job job = loadJob(o);
  CHECK(job.roi.bounds().max_m.z() == 5);
  CHECK(job.space.no_fly.size() == 1);
  CHECK(job.space.min_altitude_m == 4);
  o.min_altitude_m = 1000;
  CHECK_THROWS_WITH(loadJob(o), Catch::Contains("flight_space.min_altitude"));
}

TEST_CASE("a site without a scene: the ROI is required, the ground is its lowest point", "[io]") {
  SiteOptions o;
  CHECK_THROWS_WITH(loadSiteJob(o, "live map"), Catch::Contains("roi = missing"));
  o.roi = Region::fromBox(Box3(Vec3(-10, -8, 1.5), Vec3(10, 8, 12)));
  o.no_fly.push_back(Region::fromBox(Box3(Vec3(20, 20, 0), Vec3(25, 25, 40))));
  const Job job = loadSiteJob(o, "live map");
  CHECK(job.scene.name == "live map");
  CHECK(job.scene.mesh.empty());
  CHECK(job.space.ground_z_m == 1.5);
  CHECK(job.space.no_fly.size() == 1);
  CHECK(job.space.bounds.containsBox(job.roi.bounds()));
}
