#include "scene/scene.hpp"

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <cctype>

#include "core/error.hpp"
#include "scene/builtin_scenes.hpp"

namespace plan3d {
namespace {

constexpr double kGroundTolerance_m = 0.05;
// The ROI starts one 0.2 m voxel above the ground so that ground voxels are not part of it.
constexpr double kRoiAboveGround_m = 0.2;

bool isGroundTriangle(const TriangleMesh& mesh, size_t i, double ground_z) {
  for (uint32_t v : mesh.triangles[i]) {
    if (std::abs(mesh.vertices_m[v].z() - ground_z) >= kGroundTolerance_m) return false;
  }
  return true;
}

// Assimp 5.2's PLY reader loops forever on a header without end_header or with unknown lines,
// so PLY headers are checked here first: every line a known keyword, ended by end_header.
void checkPlyHeader(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || (line != "ply" && line != "ply\r"))
    throw InputError("scene", path, "not a PLY file (first line is not \"ply\")");
  size_t bytes = line.size() + 1;
  bool format = false;
  while (std::getline(in, line)) {
    bytes += line.size() + 1;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (word == "end_header") {
      if (!format) throw InputError("scene", path, "PLY header has no format line");
      return;
    }
    if (word == "format") {
      std::string kind;
      words >> kind;
      if (kind != "ascii" && kind != "binary_little_endian" && kind != "binary_big_endian")
        throw InputError("scene", path, "PLY format \"" + kind + "\" is not ascii or binary");
      format = true;
    } else if (word != "element" && word != "property" && word != "comment" && word != "obj_info" &&
               !word.empty()) {
      throw InputError("scene", path, "malformed PLY header line \"" + line.substr(0, 60) + "\"");
    }
    if (bytes > (1u << 20)) break;
  }
  throw InputError("scene", path, "PLY header has no end_header");
}

bool hasExtension(const std::string& path, const std::string& ext) {
  if (path.size() < ext.size()) return false;
  std::string tail = path.substr(path.size() - ext.size());
  for (char& c : tail) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return tail == ext;
}

}  // namespace

void MeshLoadOptions::check() const { requirePositive(scale, "scale"); }

TriangleMesh loadMesh(const std::string& path, const MeshLoadOptions& options) {
  options.check();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError("scene", path, "no such file");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError("scene", path, "cannot open the file for reading");
  }
  if (hasExtension(path, ".ply")) checkPlyHeader(path);
  Assimp::Importer importer;
  // Keep points and lines out: we want surfaces only.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  const aiScene* ai = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices |
                aiProcess_SortByPType | aiProcess_FindDegenerates);
  if (ai == nullptr) {
    throw InputError("scene", path, std::string("cannot read the mesh: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  for (unsigned mi = 0; mi < ai->mNumMeshes; ++mi) {
    const aiMesh* m = ai->mMeshes[mi];
    const auto base = static_cast<uint32_t>(mesh.vertices_m.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& p = m->mVertices[v];
      Eigen::Vector3d q(p.x, p.y, p.z);
      if (options.up_axis == MeshLoadOptions::UpAxis::kY) q = Eigen::Vector3d(p.x, -p.z, p.y);
      q *= options.scale;
      if (!q.allFinite()) {
        throw InputError("scene", path,
                         "vertex " + toText(v) + " of mesh " + toText(mi) + " is not finite");
      }
      mesh.vertices_m.push_back(q.cast<float>());
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points/lines left after SortByPType
      mesh.triangles.push_back({base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  // Drop zero-area triangles: they only cost traversal time.
  std::vector<std::array<uint32_t, 3>> kept;
  kept.reserve(mesh.triangles.size());
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (mesh.triangleArea(i) > 1e-12) kept.push_back(mesh.triangles[i]);
  }
  mesh.triangles.swap(kept);
  if (mesh.triangles.empty()) throw InputError("scene", path, "the file holds no triangles");
  return mesh;
}

std::vector<std::string> builtinSceneNames() {
  std::vector<std::string> names;
  for (const BuiltinScene& b : kBuiltinScenes) names.push_back(b.name);
  return names;
}

Scene makeScene(std::string name, TriangleMesh mesh, MeshLoadOptions::Ground ground) {
  if (mesh.empty()) throw InputError("scene", name, "the scene holds no triangles");
  Scene scene;
  scene.name = std::move(name);
  const Box3 all = mesh.bounds();
  scene.ground_z_m = all.min_m.z();
  // The mesh brings its own ground if flat faces at its lowest z cover most of their extent and
  // reach beyond everything else by a margin (a closed building's floor does not).
  Box3 flat(Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY));
  Box3 raised(Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY));
  double flat_area = 0;
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    Box3& target = isGroundTriangle(mesh, i, scene.ground_z_m) ? flat : raised;
    if (&target == &flat) flat_area += mesh.triangleArea(i);
    for (uint32_t v : mesh.triangles[i]) {
      target.min_m = target.min_m.cwiseMin(mesh.vertices_m[v].cast<double>());
      target.max_m = target.max_m.cwiseMax(mesh.vertices_m[v].cast<double>());
    }
  }
  constexpr double kGroundMargin_m = 1.0;
  const bool flat_covers = flat.min_m.allFinite() && flat_area >= 0.9 * flat.size().x() * flat.size().y();
  const bool flat_beyond =
      !raised.min_m.allFinite() ||
      ((flat.min_m.head<2>().array() <= raised.min_m.head<2>().array() - kGroundMargin_m).all() &&
       (flat.max_m.head<2>().array() >= raised.max_m.head<2>().array() + kGroundMargin_m).all());
  const bool has_ground = flat_covers && flat_beyond;
  // Bounds of everything that is not the ground plane.
  Box3 buildings(Vec3::Constant(INFINITY), Vec3::Constant(-INFINITY));
  for (size_t i = 0; i < mesh.triangles.size(); ++i) {
    if (has_ground && isGroundTriangle(mesh, i, scene.ground_z_m)) continue;
    for (uint32_t v : mesh.triangles[i]) {
      buildings.min_m = buildings.min_m.cwiseMin(mesh.vertices_m[v].cast<double>());
      buildings.max_m = buildings.max_m.cwiseMax(mesh.vertices_m[v].cast<double>());
    }
  }
  if (!buildings.min_m.allFinite()) buildings = all;
  buildings.min_m.z() = scene.ground_z_m;
  scene.building_bounds = buildings;

  const bool add = ground == MeshLoadOptions::Ground::kAlways ||
                   (ground == MeshLoadOptions::Ground::kAuto && !has_ground);
  if (add) {
    // Large enough that every ray from the flight space towards the ground meets it.
    const Vec3 c = buildings.center();
    const double side = 4.0 * std::max({buildings.size().x(), buildings.size().y(), 50.0});
    mesh_builder::addGround(mesh, c.x(), c.y(), side, scene.ground_z_m);
    scene.ground_added = true;
  }
  scene.mesh = std::move(mesh);

  Box3 roi = buildings;
  roi.min_m.head<2>() -= Vec2::Constant(1.0);
  roi.max_m.head<2>() += Vec2::Constant(1.0);
  roi.min_m.z() = scene.ground_z_m + kRoiAboveGround_m;
  roi.max_m.z() = std::max(buildings.max_m.z() + 0.5, roi.min_m.z() + 1.0);
  scene.roi = Region::fromBox(roi);
  return scene;
}

Scene loadScene(const std::string& spec, const MeshLoadOptions& options) {
  const std::string prefix = "builtin:";
  if (spec.rfind(prefix, 0) == 0) {
    const std::string name = spec.substr(prefix.size());
    const BuiltinScene* found = nullptr;
    std::string known;
    for (const BuiltinScene& b : kBuiltinScenes) {
      if (name == b.name) found = &b;
      known += std::string(known.empty() ? "" : ", ") + "builtin:" + b.name;
    }
    if (!found) throw InputError("scene", spec, "unknown built-in scene (known: " + known + ")");
    TriangleMesh mesh = found->make();
    return makeScene(spec, std::move(mesh), options.ground == MeshLoadOptions::Ground::kNever
                                                ? MeshLoadOptions::Ground::kNever
                                                : MeshLoadOptions::Ground::kAlways);
  }
  return makeScene(spec, loadMesh(spec, options), options.ground);
}

FlightSpace defaultFlightSpace(const Scene& scene) {
  const Box3 roi = scene.roi.bounds();
  const double extent = std::max(roi.size().x(), roi.size().y());
  // Room to fly around the ROI, growing with its size up to 40 m (the dense grids downstream
  // scale with this volume).
  const double margin = std::max(15.0, std::min(0.5 * extent, 40.0));
  FlightSpace space;
  space.ground_z_m = scene.ground_z_m;
  space.bounds.min_m = Vec3(roi.min_m.x() - margin, roi.min_m.y() - margin, scene.ground_z_m);
  space.bounds.max_m = Vec3(roi.max_m.x() + margin, roi.max_m.y() + margin,
                            roi.max_m.z() + std::max(20.0, std::min(0.5 * extent, 40.0)));
  return space;
}

}  // namespace plan3d
