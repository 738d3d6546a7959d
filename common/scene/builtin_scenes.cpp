#include "scene/builtin_scenes.hpp"

namespace plan3d {

using mesh_builder::addBox;
using mesh_builder::addGableRoof;

namespace {

// Four square pillars of side `w` under a slab, inset by `w` from its corners.
void addPillars(TriangleMesh& m, double x0, double x1, double y0, double y1, double top, double w) {
  for (double x : {x0 + w / 2, x1 - 1.5 * w}) {
    for (double y : {y0 + w / 2, y1 - 1.5 * w}) addBox(m, {x, y, 0}, {x + w, y + w, top});
  }
}

}  // namespace

TriangleMesh builtinHouse() {
  TriangleMesh m;
  // Main house: 12 x 8 m, walls 6 m, gable roof with 0.5 m eaves up to 9 m.
  addBox(m, {-6, -4, 0}, {6, 4, 6});
  addGableRoof(m, {-6.5, -4.5, 6}, {6.5, 4.5, 9}, /*ridge_along_x=*/true);
  addBox(m, {2.5, 1.0, 7}, {3.3, 1.8, 9.8});  // chimney
  // Porch in front of the door (south, -y): roof slab 6 x 3 m at 3 m on four pillars.
  addBox(m, {-3, -7, 3.0}, {3, -4, 3.3});
  addPillars(m, -3, 3, -7, -4, 3.0, 0.3);
  addBox(m, {-0.6, -4.15, 0}, {0.6, -4.0, 2.2});  // door frame, only visible from under the porch
  // Garage on the east side: 5 x 6 m, 3.5 m high; its flat roof overhangs the door side by 2 m.
  addBox(m, {6, -3, 0}, {11, 3, 3.5});
  addBox(m, {6, -3.5, 3.5}, {13, 3.5, 3.8});
  return m;
}

TriangleMesh builtinCourtyard() {
  TriangleMesh m;
  // 40 x 40 m block around a 20 x 20 m yard; wings of 10, 12, 9 and 11 m.
  addBox(m, {-20, -20, 0}, {20, -10, 10});  // south
  addBox(m, {-20, 10, 0}, {20, 20, 12});    // north
  addBox(m, {-20, -10, 0}, {-10, 10, 9});   // west
  addBox(m, {10, -10, 0}, {20, 10, 11});    // east
  // Arcade along the inner side of the south wing: 2.5 m deep gallery roof at 3.5 m on pillars.
  addBox(m, {-10, -10, 3.5}, {10, -7.5, 3.8});
  for (double x = -9.5; x <= 9.0; x += 4.75) addBox(m, {x, -8.0, 0}, {x + 0.4, -7.6, 3.5});
  // A stair tower in the north-east inner corner.
  addBox(m, {7, 6, 0}, {10, 10, 14});
  return m;
}

TriangleMesh builtinStreet() {
  TriangleMesh m;
  // Street along x, 12 m wide (|y| < 6). Houses 8 m wide with 2 m gaps, 8 m deep.
  const double heights[5] = {7.0, 8.5, 6.5, 9.0, 7.5};
  for (int side = 0; side < 2; ++side) {
    const double s = side == 0 ? 1.0 : -1.0;  // +y row faces -y and vice versa
    for (int i = 0; i < 5; ++i) {
      const double x0 = -24 + i * 10.0, x1 = x0 + 8.0;
      const double h = heights[(i + 2 * side) % 5];
      const double y_front = 6.0 * s, y_back = 14.0 * s;
      addBox(m, {x0, std::min(y_front, y_back), 0}, {x1, std::max(y_front, y_back), h});
      addGableRoof(m, {x0 - 0.3, std::min(y_front, y_back) - 0.3, h},
                   {x1 + 0.3, std::max(y_front, y_back) + 0.3, h + 3.0}, /*ridge_along_x=*/true);
      // Porch roof over the street-side door: 4 x 2 m at 2.8 m, on pillars.
      const double py0 = std::min(y_front, y_front - 2.0 * s), py1 = std::max(y_front, y_front - 2.0 * s);
      addBox(m, {x0 + 2, py0, 2.8}, {x0 + 6, py1, 3.05});
      addPillars(m, x0 + 2, x0 + 6, py0, py1, 2.8, 0.25);
    }
  }
  return m;
}

TriangleMesh builtinCanopy() {
  TriangleMesh m;
  // A petrol station: a 24 x 14 m canopy, 0.8 m thick, its underside at 5 m, on six pillars over
  // open ground, with two pump islands under it; a 12 x 8 m shop, 4 m high, 6 m behind it (+y).
  addBox(m, {-12, -7, 5.0}, {12, 7, 5.8});
  for (double x : {-9.0, 0.0, 9.0})
    for (double y : {-4.0, 4.0}) addBox(m, {x - 0.25, y - 0.25, 0}, {x + 0.25, y + 0.25, 5.0});
  for (double x : {-4.5, 4.5}) {
    addBox(m, {x - 2.5, -0.6, 0}, {x + 2.5, 0.6, 0.25});  // island kerb
    for (double px : {x - 1.5, x + 1.5}) addBox(m, {px - 0.4, -0.3, 0.25}, {px + 0.4, 0.3, 2.0});  // pumps
  }
  addBox(m, {-6, 13, 0}, {6, 21, 4});
  return m;
}

TriangleMesh builtinPorch() {
  TriangleMesh m;
  // A 10 x 8 m house, walls 5 m, gable roof to 8 m; along its whole south side (-y) a porch 4.5 m
  // deep under a roof at 2.6 m, closed at both ends by side walls, open only to the south
  // between three pillars. The front wall has a door and two window recesses under the porch.
  addBox(m, {-5, -4, 0}, {5, 4, 5});
  addGableRoof(m, {-5.4, -4.4, 5}, {5.4, 4.4, 8}, /*ridge_along_x=*/true);
  addBox(m, {-5, -8.5, 2.6}, {5, -4, 2.9});                 // porch roof
  addBox(m, {-5, -8.5, 0}, {-4.8, -4, 2.6});                // west side wall
  addBox(m, {4.8, -8.5, 0}, {5, -4, 2.6});                  // east side wall
  for (double x : {-2.5, 0.0, 2.5}) addBox(m, {x - 0.15, -8.4, 0}, {x + 0.15, -8.1, 2.6});  // pillars
  addBox(m, {-0.6, -4.2, 0}, {0.6, -4.0, 2.2});             // door frame
  for (double x : {-3.2, 3.2}) addBox(m, {x - 0.7, -4.15, 0.9}, {x + 0.7, -4.0, 2.0});  // window sills
  return m;
}

}  // namespace plan3d
