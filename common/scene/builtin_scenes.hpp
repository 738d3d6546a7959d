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

}  // namespace plan3d
