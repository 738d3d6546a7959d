// Geographic sites: GeoJSON / KML / site JSON through GDAL/OGR into the ENU frame, and every bad
// input named.
#include <catch2/catch.hpp>
#include <ogr_spatialref.h>

#include "core/error.hpp"
#include "geo/crs.hpp"
#include "geo/geo_site.hpp"
#include "geo_files.hpp"

using namespace plan3d;
using plan3d::test::writeTemp;

namespace {

const GeoOrigin kOrigin{52.0, 4.37, 43.0};

// A WGS84 square of `half_m` around local (cx, cy) as a GeoJSON ring, through the frame.
std::string ringAround(const EnuFrame& f, double cx, double cy, double half_m) {
  std::string s = "[";
  const double c[5][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
  for (int i = 0; i < 5; ++i) {
    const GeoPoint g = f.toGeo(Vec3(cx + c[i][0] * half_m, cy + c[i][1] * half_m, 0));
    s += (i ? "," : "") + std::string("[") + toText(g.longitude_deg) + "," + toText(g.latitude_deg) + "]";
  }
  return s + "]";
}

std::string feature(const std::string& props, const std::string& ring) {
  return R"({"type":"Feature","properties":)" + props + R"(,"geometry":{"type":"Polygon","coordinates":[)" + ring +
         "]}}";
}

std::string collection(const std::vector<std::string>& features) {
  std::string s = R"({"type":"FeatureCollection","features":[)";
  for (size_t i = 0; i < features.size(); ++i) s += (i ? "," : "") + features[i];
  return s + "]}";
}

std::string originFeature(const GeoOrigin& o) {
  return R"({"type":"Feature","properties":{"role":"origin","height_m":)" + toText(o.height_m) +
         R"(},"geometry":{"type":"Point","coordinates":[)" + toText(o.longitude_deg) + "," + toText(o.latitude_deg) +
         "]}}";
}

}  // namespace

TEST_CASE("geo site: a GeoJSON site in WGS84 lands in the ENU frame", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string path = writeTemp(
      "site.geojson",
      collection({originFeature(kOrigin),
                  feature(R"({"role":"roi","floor_m":0,"ceiling_m":12})", ringAround(f, 0, 0, 10)),
                  feature(R"({"role":"no_fly","floor_m":0,"ceiling_m":30,"name":"tree"})", ringAround(f, 25, 5, 3)),
                  feature(R"({"role":"flight_area","floor_m":0,"ceiling_m":60})", ringAround(f, 0, 0, 60))}));
  const Site site = loadGeoSite(path);
  REQUIRE(site.origin);
  CHECK(site.origin->latitude_deg == 52.0);
  CHECK(site.origin->height_m == 43.0);
  REQUIRE(site.has_roi);
  REQUIRE(site.roi.kind == Region::Kind::kPrism);
  const Box3 roi = site.roi.bounds();
  // toText keeps 10 digits: ~1e-8 degrees, under a millimetre.
  CHECK((roi.min_m - Vec3(-10, -10, 0)).norm() < 2e-3);
  CHECK((roi.max_m - Vec3(10, 10, 12)).norm() < 2e-3);
  REQUIRE(site.no_fly.size() == 1);
  CHECK((site.no_fly[0].bounds().center() - Vec3(25, 5, 15)).norm() < 2e-3);
  REQUIRE(site.flight_area);
  CHECK(site.flight_area->bounds().max_m.z() == Approx(60));
}

TEST_CASE("geo site: heights above the ground or above the origin", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string zones = writeTemp(
      "zones_heights.geojson",
      collection({feature(R"({"role":"roi","floor_m":0,"ceiling_m":12})", ringAround(f, 0, 0, 10)),
                  feature(R"({"role":"no_fly","floor_m":0,"ceiling_m":5,"heights":"origin"})", ringAround(f, 30, 0, 2))}));
  const std::string site = writeTemp("site_heights.json", R"({"origin":{"latitude_deg":52.0,"longitude_deg":4.37,"height_m":43},
    "flight_space":{"ground_z_m":-2.5},"zones":{"file":")" + zones + R"("}})");
  const Site s = loadGeoSite(site);
  CHECK(s.roi.bounds().min_m.z() == Approx(-2.5));   // above the ground
  CHECK(s.roi.bounds().max_m.z() == Approx(9.5));
  CHECK(s.no_fly.at(0).bounds().min_m.z() == Approx(0));  // above the origin
}

TEST_CASE("geo site: the site JSON's own lon/lat polygons", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string path = writeTemp("site_lonlat.json", R"({"origin":{"latitude_deg":52.0,"longitude_deg":4.37,"height_m":43},
    "roi":{"polygon_lonlat":)" + ringAround(f, 5, 5, 8) + R"(,"floor_m":0,"ceiling_m":15},
    "no_fly":[{"box":{"min":[20,20,0],"max":[25,25,10]}}]})");
  const Site s = loadGeoSite(path);
  CHECK((s.roi.bounds().center() - Vec3(5, 5, 7.5)).norm() < 2e-3);
  CHECK(s.no_fly.at(0).kind == Region::Kind::kBox);
}

TEST_CASE("geo site: a KML drawn in Google Earth, roles from names and ExtendedData", "[geo]") {
  const EnuFrame f(kOrigin);
  auto kmlRing = [&](double cx, double cy, double h) {
    std::string s;
    const double c[5][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {-1, -1}};
    for (auto& k : c) {
      const GeoPoint g = f.toGeo(Vec3(cx + k[0] * h, cy + k[1] * h, 0));
      s += toText(g.longitude_deg) + "," + toText(g.latitude_deg) + ",0 ";
    }
    return s;
  };
  auto placemark = [&](const std::string& name, const std::string& data, const std::string& ring) {
    return "<Placemark><name>" + name + "</name><ExtendedData>" + data +
           "</ExtendedData><Polygon><outerBoundaryIs><LinearRing><coordinates>" + ring +
           "</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>";
  };
  const std::string heights = R"(<Data name="floor_m"><value>0</value></Data><Data name="ceiling_m"><value>20</value></Data>)";
  const std::string path = writeTemp(
      "site.kml", R"(<?xml version="1.0" encoding="UTF-8"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document>)" +
                      std::string("<Placemark><name>origin</name><Point><coordinates>4.37,52.0,43</coordinates></Point></Placemark>") +
                      placemark("ROI church", heights, kmlRing(0, 0, 12)) +
                      placemark("No-fly: school yard", heights, kmlRing(-30, 10, 5)) + "</Document></kml>");
  const Site s = loadGeoSite(path);
  REQUIRE(s.origin);
  CHECK(s.origin->height_m == Approx(43));
  CHECK((s.roi.bounds().max_m - Vec3(12, 12, 20)).norm() < 2e-3);
  REQUIRE(s.no_fly.size() == 1);
  CHECK((s.no_fly[0].bounds().center() - Vec3(-30, 10, 10)).norm() < 2e-3);
}

TEST_CASE("geo site: a source in a projected CRS (EPSG:28992) goes through PROJ", "[geo]") {
  // Around the Amersfoort tower, RD New's defining point (155000, 463000).
  const double x0 = 155000, y0 = 463000;
  std::string ring = "[";
  const double c[5][2] = {{-10, -10}, {10, -10}, {10, 10}, {-10, 10}, {-10, -10}};
  for (int i = 0; i < 5; ++i) ring += (i ? "," : "") + std::string("[") + toText(x0 + c[i][0]) + "," + toText(y0 + c[i][1]) + "]";
  ring += "]";
  const std::string rd = R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::28992"}},"features":[)" +
                         feature(R"({"role":"roi","floor_m":0,"ceiling_m":40})", ring) + "]}";
  const std::string zones = writeTemp("rd.geojson", rd);
  // The origin: the tower's WGS84 position as GDAL/OSR gives it, asked for independently here.
  OGRSpatialReference src, dst;
  src.importFromEPSG(28992);
  dst.importFromEPSG(4326);
  src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  dst.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformation* t = OGRCreateCoordinateTransformation(&src, &dst);
  REQUIRE(t);
  double lon = x0, lat = y0;
  REQUIRE(t->Transform(1, &lon, &lat));
  OGRCoordinateTransformation::DestroyCT(t);
  // The tower is at about 52.1552 N, 5.3872 E (Amersfoort datum; WGS84 differs by ~100 m).
  CHECK(lat == Approx(52.1552).margin(0.002));
  CHECK(lon == Approx(5.3872).margin(0.002));
  const std::string site = writeTemp("rd_site.json", R"({"origin":{"latitude_deg":)" + toText(lat) + R"(,"longitude_deg":)" +
                                                         toText(lon) + R"(,"height_m":0},"zones":{"file":")" + zones + R"("}})");
  const Site s = loadGeoSite(site);
  const Box3 b = s.roi.bounds();
  // RD's scale factor near its origin is 0.9999079: 20 m on the grid is 20.002 m on the ground.
  CHECK(b.center().head<2>().norm() < 0.01);
  CHECK(b.size().x() == Approx(20.0).epsilon(2e-4));
  CHECK(b.size().y() == Approx(20.0).epsilon(2e-4));
  // The same file with its CRS overridden in the site.
  const std::string noc = writeTemp("rd_nocrs.geojson", collection({feature(R"({"role":"roi","floor_m":0,"ceiling_m":40})", ring)}));
  const std::string site2 = writeTemp("rd_site2.json", R"({"origin":{"latitude_deg":)" + toText(lat) + R"(,"longitude_deg":)" +
                                                          toText(lon) + R"(,"height_m":0},"zones":{"file":")" + noc +
                                                          R"(","crs":"EPSG:28992"}})");
  CHECK((loadGeoSite(site2).roi.bounds().center() - b.center()).norm() < 1e-6);
}

TEST_CASE("geo site: bad input names the field and the value", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string roi = feature(R"({"role":"roi","floor_m":0,"ceiling_m":12})", ringAround(f, 0, 0, 10));
  const std::string zones = writeTemp("ok_zones.geojson", collection({roi}));
  SECTION("latitude out of range") {
    const std::string p = writeTemp("bad_lat.json", R"({"origin":{"latitude_deg":95,"longitude_deg":4.37},"zones":{"file":")" + zones + R"("}})");
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("origin.latitude_deg = 95") && Catch::Contains("[-90, 90]"));
  }
  SECTION("an unknown CRS") {
    const std::string p = writeTemp("bad_crs.json", R"({"origin":{"latitude_deg":52,"longitude_deg":4.37},"zones":{"file":")" + zones +
                                                         R"(","crs":"EPSG:999999"}})");
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains(".crs = EPSG:999999") && Catch::Contains("unknown CRS"));
  }
  SECTION("a self-intersecting polygon") {
    std::string bow = "[";
    const double c[5][2] = {{-10, -10}, {10, 10}, {10, -10}, {-10, 10}, {-10, -10}};
    for (int i = 0; i < 5; ++i) {
      const GeoPoint g = f.toGeo(Vec3(c[i][0], c[i][1], 0));
      bow += (i ? "," : "") + std::string("[") + toText(g.longitude_deg) + "," + toText(g.latitude_deg) + "]";
    }
    bow += "]";
    const std::string p = writeTemp("bow.geojson", collection({originFeature(kOrigin),
                                                               feature(R"({"role":"no_fly","floor_m":0,"ceiling_m":9})", bow)}));
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("bow.geojson feature 1 (no_fly).footprint") &&
                                          Catch::Contains("intersects itself"));
  }
  SECTION("a zone without heights") {
    const std::string p = writeTemp("noheight.geojson",
                                    collection({originFeature(kOrigin), feature(R"({"role":"no_fly"})", ringAround(f, 5, 5, 2))}));
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("noheight.geojson feature 1 (no_fly).floor_m = missing"));
  }
  SECTION("a KML without polygons") {
    const std::string p = writeTemp("points.kml", R"(<?xml version="1.0"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document>
      <Placemark><name>origin</name><Point><coordinates>4.37,52.0,0</coordinates></Point></Placemark></Document></kml>)");
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("points.kml = no polygons"));
  }
  SECTION("zones kilometres from the origin") {
    const std::string p = writeTemp("far.geojson", collection({originFeature(kOrigin),
                                                               feature(R"({"role":"roi","floor_m":0,"ceiling_m":9})", ringAround(f, 7000, 0, 10))}));
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("far.geojson feature 1 (roi).polygon[0]") &&
                                          Catch::Contains("7 km from the site's origin"));
  }
  SECTION("geographic zones without an origin") {
    CHECK_THROWS_WITH(loadGeoSite(zones), Catch::Contains("origin = missing"));
  }
  SECTION("a polygon without a role") {
    const std::string p = writeTemp("norole.geojson", collection({originFeature(kOrigin),
                                                                  feature(R"({"floor_m":0,"ceiling_m":9})", ringAround(f, 0, 0, 3))}));
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("norole.geojson feature 1.role = missing"));
  }
  SECTION("an unreadable source") {
    const std::string p = writeTemp("garbage.kml", "this is not KML");
    CHECK_THROWS_WITH(loadGeoSite(p), Catch::Contains("garbage.kml"));
  }
}

TEST_CASE("crs: an unknown CRS is an input error naming the option", "[geo]") {
  CHECK_THROWS_WITH(CrsToWgs84("EPSG:123456789", "scene_crs"), Catch::Contains("scene_crs = EPSG:123456789"));
  CHECK_THROWS_WITH(CrsToWgs84("not a crs", "scene_crs"), Catch::Contains("unknown CRS"));
}

#include <random>

#include "pipeline/job.hpp"

TEST_CASE("flight area: the zones outside a concave area leave exactly the area", "[geo]") {
  // An L shape, clockwise, inside a larger box.
  const std::vector<Vec2> area = {{0, 0}, {0, 40}, {15, 40}, {15, 15}, {40, 15}, {40, 0}};
  const Box3 bounds(Vec3(-5, -5, 0), Vec3(45, 45, 30));
  const std::vector<PolygonPrism> outside = outsideOfArea(area, bounds);
  REQUIRE(outside.size() == 2);
  for (size_t i = 0; i < outside.size(); ++i) REQUIRE_NOTHROW(outside[i].check("outside[" + toText(i) + "]"));
  const PolygonPrism inside{area, 0, 30};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-5, 45), z(0, 30);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 p(x(rng), x(rng), z(rng));
    const bool in_zone = outside[0].contains(p) || outside[1].contains(p);
    CHECK(in_zone != inside.contains(p));
  }
}

TEST_CASE("flight area: a job keeps the drone inside the site's drawn area", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string zones = writeTemp(
      "area.geojson", collection({originFeature(kOrigin),
                                  feature(R"({"role":"flight_area","floor_m":0,"ceiling_m":40})", ringAround(f, 0, 0, 30)),
                                  feature(R"({"role":"no_fly","floor_m":0,"ceiling_m":40})", ringAround(f, 25, 25, 2))}));
  SiteOptions o;
  o.site_file = zones;
  const Job job = loadJob(o);
  REQUIRE(job.flight_area);
  CHECK(job.area_zones == 2);
  CHECK(job.drawnNoFly().size() == 1);
  CHECK(job.space.bounds.max_m.x() == Approx(30).margin(1e-3));
  const Vec3 half(0.5, 0.5, 0.5);
  CHECK(job.space.allows(Vec3(0, 20, 10), half));
  CHECK_FALSE(job.space.allows(Vec3(0, 29.8, 10), half));  // the box would poke out of the area
  CHECK_FALSE(job.space.allows(Vec3(25, 25, 10), half));   // the drawn no-fly zone
  CHECK(job.missionSite().flight_area_m.size() == 4);
  CHECK(job.missionSite().space.no_fly.size() == 1);
}

TEST_CASE("scene crs: a mesh in EPSG:28992 plus its tile offset lands at the site's origin", "[geo]") {
  // A 10 x 10 x 5 m block whose tile origin is 5 m south-west of the Amersfoort tower (RD 155000, 463000).
  const std::string obj = writeTemp("rd_block.obj",
                                    "v 0 0 0\nv 10 0 0\nv 10 10 0\nv 0 10 0\nv 0 0 5\nv 10 0 5\nv 10 10 5\nv 0 10 5\n"
                                    "f 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n");
  OGRSpatialReference src, dst;
  src.importFromEPSG(28992);
  dst.importFromEPSG(4326);
  src.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  dst.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  OGRCoordinateTransformation* t = OGRCreateCoordinateTransformation(&src, &dst);
  REQUIRE(t);
  double lon = 155000, lat = 463000;
  REQUIRE(t->Transform(1, &lon, &lat));
  OGRCoordinateTransformation::DestroyCT(t);
  SiteOptions o;
  o.scene = obj;
  o.scene_crs = "EPSG:28992";
  o.scene_offset_m = Vec3(154995, 462995, 43.3);  // the tile origin, NAP -> ellipsoidal
  const Scene s = placeSceneInEnu(o, GeoOrigin{lat, lon, 43.3});
  const Box3 b = s.building_bounds;
  CHECK(b.center().head<2>().norm() < 0.01);               // the block's centre is the tower
  CHECK(b.size().x() == Approx(10).epsilon(2e-4));          // RD's scale there: 0.9999
  CHECK(s.ground_z_m == Approx(0).margin(1e-3));            // NAP 0 at the origin's height
  CHECK(b.max_m.z() == Approx(5).margin(1e-3));
  o.scene_crs = "EPSG:4326";  // read as degrees, the block lands far away
  CHECK_THROWS_WITH(placeSceneInEnu(o, GeoOrigin{lat, lon, 43.3}), Catch::Contains("scene_crs = EPSG:4326"));
}

namespace {

// The same regions, vertex by vertex, within tol_m.
void requireSameRegion(const Region& a, const Region& b, double tol_m) {
  REQUIRE(a.kind == b.kind);
  if (a.kind == Region::Kind::kBox) {
    CHECK((a.box.min_m - b.box.min_m).norm() <= tol_m);
    CHECK((a.box.max_m - b.box.max_m).norm() <= tol_m);
    return;
  }
  REQUIRE(a.prism.footprint_m.size() == b.prism.footprint_m.size());
  for (size_t i = 0; i < a.prism.footprint_m.size(); ++i)
    CHECK((a.prism.footprint_m[i] - b.prism.footprint_m[i]).norm() <= tol_m);
  CHECK(std::abs(a.prism.z_min_m - b.prism.z_min_m) <= tol_m);
  CHECK(std::abs(a.prism.z_max_m - b.prism.z_max_m) <= tol_m);
}

void requireSameSite(const Site& a, const Site& b) {
  REQUIRE(a.origin.has_value() == b.origin.has_value());
  if (a.origin) CHECK(*a.origin == *b.origin);
  REQUIRE(a.has_roi == b.has_roi);
  if (a.has_roi) requireSameRegion(a.roi, b.roi, 1e-9);
  REQUIRE(a.no_fly.size() == b.no_fly.size());
  for (size_t i = 0; i < a.no_fly.size(); ++i) requireSameRegion(a.no_fly[i], b.no_fly[i], 1e-9);
  REQUIRE(a.flight_area.has_value() == b.flight_area.has_value());
  if (a.flight_area) requireSameRegion(Region::fromPrism(*a.flight_area), Region::fromPrism(*b.flight_area), 1e-9);
  CHECK(a.ground_z_m == b.ground_z_m);
}

}  // namespace

TEST_CASE("geo site: a site file as one JSON in WGS84 (a plan request's) places its zones as the file does", "[geo]") {
  const EnuFrame f(kOrigin);
  SECTION("a GeoJSON site: origin point, ROI, no-fly zone, flight area") {
    const std::string path = writeTemp(
        "sent.geojson",
        collection({originFeature(kOrigin),
                    feature(R"({"role":"roi","floor_m":0,"ceiling_m":12})", ringAround(f, 0, 0, 10)),
                    feature(R"({"role":"no_fly","floor_m":2,"ceiling_m":30,"heights":"origin"})", ringAround(f, 25, 5, 3)),
                    feature(R"({"role":"flight_area","floor_m":0,"ceiling_m":60})", ringAround(f, 0, 0, 60))}));
    const Json sent = selfContainedSiteJson(path);
    CHECK_FALSE(sent.contains("zones"));
    CHECK(sent.at("roi").contains("polygon_lonlat"));
    CHECK(sent.at("no_fly").at(0).at("heights") == "origin");
    // Through text, as a request carries it.
    requireSameSite(geoSiteFromJson(Json::parse(sent.dump()), "request.site"), loadGeoSite(path));
  }
  SECTION("a site JSON naming a zones file, its own box and ground") {
    const std::string zones = writeTemp(
        "sent_zones.geojson",
        collection({feature(R"({"role":"roi","floor_m":0,"ceiling_m":12})", ringAround(f, 0, 0, 10)),
                    feature(R"({"role":"no_fly","floor_m":0,"ceiling_m":5})", ringAround(f, 30, 0, 2))}));
    const std::string path = writeTemp("sent_site.json", R"({"origin":{"latitude_deg":52.0,"longitude_deg":4.37,"height_m":43},
      "flight_space":{"ground_z_m":-2.5},"no_fly":[{"box":{"min":[20,20,0],"max":[25,25,10]}}],"zones":{"file":")" + zones +
                                                             R"("}})");
    const Json sent = selfContainedSiteJson(path);
    CHECK_FALSE(sent.contains("zones"));
    REQUIRE(sent.at("no_fly").size() == 2);
    requireSameSite(geoSiteFromJson(Json::parse(sent.dump()), "request.site"), loadGeoSite(path));
  }
  SECTION("a local site JSON goes as it is") {
    const std::string path = writeTemp("sent_local.json", R"({"roi":{"box":{"min":[-5,-5,0],"max":[5,5,9]}}})");
    CHECK(selfContainedSiteJson(path) == Json::parse(R"({"roi":{"box":{"min":[-5,-5,0],"max":[5,5,9]}}})"));
  }
  SECTION("a bad file is named as the file, before anything is sent") {
    const std::string path = writeTemp("sent_noheight.geojson",
                                       collection({originFeature(kOrigin), feature(R"({"role":"no_fly"})", ringAround(f, 5, 5, 2))}));
    CHECK_THROWS_WITH(selfContainedSiteJson(path), Catch::Contains("sent_noheight.geojson feature 1 (no_fly).floor_m = missing"));
  }
}

TEST_CASE("geo site: a site in place is checked at the boundary, naming the request's field and value", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string origin = R"("origin":{"latitude_deg":52.0,"longitude_deg":4.37,"height_m":43})";
  auto site = [](const std::string& text) { return Json::parse(text); };
  SECTION("an origin's latitude out of range") {
    CHECK_THROWS_WITH(geoSiteFromJson(site(R"({"origin":{"latitude_deg":123,"longitude_deg":4.37}})"), "request.site"),
                      Catch::Contains("request.site.origin.latitude_deg = 123") && Catch::Contains("[-90, 90]"));
  }
  SECTION("a polygon vertex's latitude out of range") {
    CHECK_THROWS_WITH(
        geoSiteFromJson(site("{" + origin + R"(,"roi":{"polygon_lonlat":[[4.37,52],[4.371,52],[4.371,95]],"floor_m":0,"ceiling_m":9}})"),
                        "request.site"),
        Catch::Contains("request.site.roi.polygon_lonlat[2].latitude_deg = 95"));
  }
  SECTION("a self-intersecting polygon") {
    std::string bow = "[";
    const double c[4][2] = {{-10, -10}, {10, 10}, {10, -10}, {-10, 10}};
    for (int i = 0; i < 4; ++i) {
      const GeoPoint g = f.toGeo(Vec3(c[i][0], c[i][1], 0));
      bow += (i ? "," : "") + std::string("[") + toText(g.longitude_deg) + "," + toText(g.latitude_deg) + "]";
    }
    bow += "]";
    CHECK_THROWS_WITH(
        geoSiteFromJson(site("{" + origin + R"(,"no_fly":[{"polygon_lonlat":)" + bow + R"(,"floor_m":0,"ceiling_m":9}]})"),
                        "request.site"),
        Catch::Contains("request.site.no_fly[0].footprint") && Catch::Contains("intersects itself"));
  }
  SECTION("zones kilometres from the origin") {
    CHECK_THROWS_WITH(geoSiteFromJson(site("{" + origin + R"(,"roi":{"polygon_lonlat":)" + ringAround(f, 0, 7000, 10) +
                                           R"(,"floor_m":0,"ceiling_m":9}})"),
                                      "request.site"),
                      Catch::Contains("request.site.roi.polygon_lonlat[0]") && Catch::Contains("7 km from the site's origin"));
  }
  SECTION("lon/lat polygons without an origin, and a zones file (files are not sent)") {
    CHECK_THROWS_WITH(geoSiteFromJson(site(R"({"roi":{"polygon_lonlat":)" + ringAround(f, 0, 0, 10) +
                                           R"(,"floor_m":0,"ceiling_m":9}})"),
                                      "request.site"),
                      Catch::Contains("request.site.roi.polygon_lonlat = present") && Catch::Contains("origin"));
    CHECK_THROWS_WITH(geoSiteFromJson(site("{" + origin + R"(,"zones":{"file":"/etc/passwd"}})"), "request.site"),
                      Catch::Contains("request.site.zones") && Catch::Contains("read only from a site file"));
  }
  SECTION("without an origin of its own, it takes the one given (the planner's) and lands in that frame") {
    const Site s = geoSiteFromJson(site(R"({"roi":{"polygon_lonlat":)" + ringAround(f, 5, -5, 8) +
                                        R"(,"floor_m":0,"ceiling_m":15}})"),
                                   "request.site", kOrigin);
    REQUIRE(s.origin);
    CHECK(*s.origin == kOrigin);
    CHECK((s.roi.bounds().center() - Vec3(5, -5, 7.5)).norm() < 2e-3);
  }
}

TEST_CASE("origins: one frame within a millimetre", "[geo]") {
  const EnuFrame f(kOrigin);
  CHECK(sameOrigin(kOrigin, kOrigin));
  CHECK(sameOrigin(kOrigin, GeoOrigin{kOrigin.latitude_deg, kOrigin.longitude_deg, kOrigin.height_m + 0.0005}));
  CHECK_FALSE(sameOrigin(kOrigin, GeoOrigin{kOrigin.latitude_deg, kOrigin.longitude_deg, kOrigin.height_m + 0.002}));
  CHECK(sameOrigin(kOrigin, f.toGeo(Vec3(0.0007, 0, 0))));
  CHECK_FALSE(sameOrigin(kOrigin, f.toGeo(Vec3(0, 0.0015, 0))));
  CHECK(originText(kOrigin) == "52.0000000, 4.3700000, 43.000 m");
}

TEST_CASE("site options: a site in place over a site file: its ROI wins, zones add, one origin", "[geo]") {
  const EnuFrame f(kOrigin);
  const std::string file = writeTemp("merge_file.json", R"({"origin":{"latitude_deg":52.0,"longitude_deg":4.37,"height_m":43},
    "roi":{"box":{"min":[-5,-5,0],"max":[5,5,9]}},"no_fly":[{"box":{"min":[20,20,0],"max":[25,25,10]}}],
    "flight_space":{"box":{"min":[-40,-40,0],"max":[40,40,30]},"ground_z_m":0}})");
  SiteOptions o;
  o.site_file = file;
  o.inline_site = Json::parse(R"({"roi":{"polygon_lonlat":)" + ringAround(f, 2, 2, 3) +
                              R"(,"floor_m":0,"ceiling_m":6},"no_fly":[{"polygon_lonlat":)" + ringAround(f, -20, -20, 2) +
                              R"(,"floor_m":0,"ceiling_m":20}]})");
  const Job job = loadSiteJob(o, "merged");
  REQUIRE(job.origin);
  CHECK(*job.origin == kOrigin);
  CHECK(job.roi.kind == Region::Kind::kPrism);
  CHECK((job.roi.bounds().center() - Vec3(2, 2, 3)).norm() < 2e-3);
  REQUIRE(job.space.no_fly.size() == 2);  // the file's, then the one given
  CHECK((job.space.no_fly[1].bounds().center() - Vec3(-20, -20, 10)).norm() < 2e-3);
  CHECK(job.space.bounds.max_m.x() == Approx(40));  // the file's flight box stays
  SECTION("another origin is refused, naming both") {
    o.inline_site["origin"] = {{"latitude_deg", 52.001}, {"longitude_deg", 4.37}, {"height_m", 43}};
    CHECK_THROWS_WITH(loadSiteJob(o, "merged"), Catch::Contains("site.inline_site.origin = 52.0010000, 4.3700000") &&
                                                    Catch::Contains("differs from the site file's origin (52.0000000"));
  }
}
