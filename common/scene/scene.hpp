#pragma once
/// Scenes: the triangle mesh we plan for (ground truth in simulation), with its ground and ROI.

#include <string>
#include <vector>

#include "core/fields.hpp"
#include "core/geometry.hpp"
#include "scene/mesh.hpp"

namespace plan3d {

struct MeshLoadOptions {
  enum class UpAxis { kZ, kY };
  enum class Ground { kAuto, kAlways, kNever };
  /// Files with y up (glTF, many OBJ exports) become z up: (x, y, z) -> (x, -z, y).
  UpAxis up_axis = UpAxis::kZ;
  double scale = 1.0;  ///< multiplies every coordinate (e.g. 0.01 for centimetres)
  /// kAuto adds a ground plane at the lowest z unless the mesh already has one (horizontal faces
  /// at its lowest z covering most of its footprint).
  Ground ground = Ground::kAuto;

  void check() const;
  template <class V>
  void fields(V&& v) {
    v(Field{"up_axis", "up-axis", "up axis of the mesh file (y-up becomes z-up)"}, up_axis);
    v(Field{"scale", "scale", "scale applied to the mesh file's coordinates"}, scale);
    v(Field{"ground", "ground", "add a ground plane at the lowest z"}, ground);
  }
};

template <>
struct EnumNames<MeshLoadOptions::UpAxis> {
  static constexpr std::array<std::pair<MeshLoadOptions::UpAxis, const char*>, 2> values{
      {{MeshLoadOptions::UpAxis::kZ, "z"}, {MeshLoadOptions::UpAxis::kY, "y"}}};
};
template <>
struct EnumNames<MeshLoadOptions::Ground> {
  static constexpr std::array<std::pair<MeshLoadOptions::Ground, const char*>, 3> values{
      {{MeshLoadOptions::Ground::kAuto, "auto"}, {MeshLoadOptions::Ground::kAlways, "always"},
       {MeshLoadOptions::Ground::kNever, "never"}}};
};

/// Loads a triangle mesh with assimp (OBJ, PLY, glTF, STL, ...), applying up axis and scale.
/// Throws InputError naming the file when it is missing, unreadable or holds no triangles.
TriangleMesh loadMesh(const std::string& path, const MeshLoadOptions& options = {});

struct Scene {
  std::string name;         ///< "builtin:house" or the file path
  TriangleMesh mesh;        ///< all geometry that blocks rays and flight, ground included
  Box3 building_bounds;     ///< bounds of the geometry above the ground
  double ground_z_m = 0;    ///< height of the ground plane
  bool ground_added = false;
  Region roi;               ///< default region of interest: the buildings, above the ground
};

/// Names of the built-in procedural scenes (kBuiltinScenes: "house", "courtyard", "street", "canopy", "porch").
std::vector<std::string> builtinSceneNames();

/// "builtin:NAME" builds a procedural scene; anything else is a mesh file path.
/// Throws InputError (field "scene") for an unknown builtin name or a bad file.
Scene loadScene(const std::string& spec, const MeshLoadOptions& options = {});

/// Builds a scene from a mesh (used by loadScene; exposed for tests and tools).
Scene makeScene(std::string name, TriangleMesh mesh, MeshLoadOptions::Ground ground);

/// The default flight space around a scene: the ROI grown by a horizontal margin that scales with
/// its size, up to well above the roof, with the default minimum altitude.
FlightSpace defaultFlightSpace(const Scene& scene);

}  // namespace plan3d
