// Contact imprinting (MeshOptions::contactGap): the edges of an object resting on a face are cut
// into it, so that no patch straddles the line where they touch.
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <cmath>

using namespace rg;
using namespace rgtest;

namespace {

// A 4 x 4 floor (z = 0, facing +z) with a 1 x 2 x 1 box resting on it, footprint [1,2] x [1,3].
Scene boxOnFloor(double lift = 0.0) {
  Scene s;
  const int m = addMaterial(s, RGB(0.5), RGB(0.0));
  const Vec3 up(2, 2, 1);
  addQuad(s, Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 4, 0), Vec3(0, 4, 0), m, &up);
  addBox(s, Vec3(1, 1, lift), Vec3(2, 3, 1 + lift), m);
  return s;
}

bool inFootprint(const Vec3& p, double tol) {
  return p.x >= 1 - tol && p.x <= 2 + tol && p.y >= 1 - tol && p.y <= 3 + tol;
}

}  // namespace

// The floor is cut along the box's footprint: every floor patch lies inside it or outside it,
// the pieces tile the floor (area 16) and the footprint (area 2) exactly, and none is longer
// than a grid cell (the shortest cut, 1, here). Without imprinting the floor stays one quad.
TEST(Imprint, BoxOnFloorIsCutIntoTheFloor) {
  const PatchMesh m = meshScene(boxOnFloor());
  EXPECT_EQ(m.report.imprinted, 1);  // the floor; the box's faces meet nothing in their planes
  EXPECT_EQ(m.report.contactEdges, 4);  // (here along the grid's lines: no cell is crossed)
  const double tol = 1e-12;
  double floorArea = 0, inside = 0;
  int floorPatches = 0;
  for (const Patch& p : m.patches) {
    if (p.sourceFace != 0) continue;
    ++floorPatches;
    floorArea += p.area;
    EXPECT_NEAR(p.normal.z, 1.0, 1e-12);
    const bool in = inFootprint(p.poly.centroid(), 0);
    for (int k = 0; k < p.poly.n; ++k) {
      EXPECT_NEAR(p.poly.v[k].z, 0.0, 1e-15);
      if (in) EXPECT_TRUE(inFootprint(p.poly.v[k], tol)) << "patch inside the footprint reaches out";
      else {
        const Vec3& v = p.poly.v[k];
        const bool strictlyIn = v.x > 1 + tol && v.x < 2 - tol && v.y > 1 + tol && v.y < 3 - tol;
        EXPECT_FALSE(strictlyIn) << "patch outside the footprint reaches in";
      }
    }
    if (in) inside += p.area;
    for (int k = 0; k < p.poly.n; ++k)
      EXPECT_LE(glm::length(p.poly.v[(k + 1) % p.poly.n] - p.poly.v[k]), std::sqrt(2.0) + 1e-12);
  }
  EXPECT_GT(floorPatches, 2);
  EXPECT_NEAR(floorArea, 16.0, 1e-12);
  EXPECT_NEAR(inside, 2.0, 1e-12);

  MeshOptions off;
  off.contactGap = 0;
  const PatchMesh plain = meshScene(boxOnFloor(), off);
  EXPECT_EQ(plain.report.imprinted, 0);
  int plainFloor = 0;
  for (const Patch& p : plain.patches) plainFloor += p.sourceFace == 0;
  EXPECT_EQ(plainFloor, 1);
}

// Which edges cut: within the gap (1e-3 of the diagonal, here 4.9e-3) of the plane and on the
// face's front side. A box lifted by 1e-4 still cuts the floor; lifted by 1e-2 it does not; a
// box below the floor (touching it from behind) does not either.
TEST(Imprint, OnlyEdgesNearTheFrontOfTheFaceCut) {
  EXPECT_EQ(meshScene(boxOnFloor(1e-4)).report.imprinted, 1);
  EXPECT_EQ(meshScene(boxOnFloor(1e-2)).report.imprinted, 0);
  EXPECT_EQ(meshScene(boxOnFloor(-1.0)).report.imprinted, 0);  // the box spans z in [-1, 0]
  MeshOptions wide;
  wide.contactGap = 0.01;  // 4.9e-2: now the 1e-2 lift is in contact
  EXPECT_EQ(meshScene(boxOnFloor(1e-2), wide).report.imprinted, 1);
}

// A box that crosses the floor's edge cuts only the part inside the floor, and a box exactly
// at the floor's corner cuts along two edges only (the other two lie on the floor's boundary).
TEST(Imprint, CutsAreClippedToTheFace) {
  Scene s;
  const int m = addMaterial(s, RGB(0.5), RGB(0.0));
  const Vec3 up(2, 2, 1);
  addQuad(s, Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 4, 0), Vec3(0, 4, 0), m, &up);
  addBox(s, Vec3(3, 3, 0), Vec3(5, 5, 1), m);  // over the corner (4, 4)
  addBox(s, Vec3(0, 0, 0), Vec3(1, 1, 1), m);  // in the corner (0, 0)
  const PatchMesh mesh = meshScene(s);
  EXPECT_EQ(mesh.report.imprinted, 1);
  EXPECT_EQ(mesh.report.contactEdges, 4);  // two edges of each box enter the floor
  double floorArea = 0, covered = 0;
  for (const Patch& p : mesh.patches) {
    if (p.sourceFace != 0) continue;
    floorArea += p.area;
    const Vec3 c = p.poly.centroid();
    if ((c.x > 3 && c.y > 3) || (c.x < 1 && c.y < 1)) covered += p.area;
  }
  EXPECT_NEAR(floorArea, 16.0, 1e-12);
  EXPECT_NEAR(covered, 2.0, 1e-12);  // 1 x 1 under each box
}
