#pragma once
/// Procedural scenes with concave parts that an overhead pattern cannot see. Ground at z = 0 is
/// not included (loadScene adds it). Centred near the origin, metres, z up.

#include "scene/mesh.hpp"

namespace plan3d {

/// A gabled house with a porch roof on four pillars in front of the door and an attached garage
/// whose flat roof overhangs its door side by 2 m.
TriangleMesh builtinHouse();
/// A closed block of four wings of different heights around an inner yard, with an arcade (a
/// gallery roof on pillars) along the inside of the south wing.
TriangleMesh builtinCourtyard();
/// Two facing rows of five gabled houses across a 12 m street; every house has a porch roof on
/// the street side.
TriangleMesh builtinStreet();
/// A petrol station: a large canopy on six pillars over open ground with pump islands under it,
/// and a shop behind it. What an overhead pattern sees least: the ground and pumps under the canopy.
TriangleMesh builtinCanopy();
/// A house whose whole front is a deep porch (4.5 m, roof at 2.6 m) closed at both ends, with a
/// door and windows under it: seen only from in front of it, low.
TriangleMesh builtinPorch();

/// The built-in scenes: "builtin:" + name.
struct BuiltinScene {
  const char* name;
  TriangleMesh (*make)();
};
inline constexpr BuiltinScene kBuiltinScenes[] = {{"house", builtinHouse},   {"courtyard", builtinCourtyard},
                                                  {"street", builtinStreet}, {"canopy", builtinCanopy},
                                                  {"porch", builtinPorch}};

}  // namespace plan3d
