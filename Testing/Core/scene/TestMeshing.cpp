#include "Error.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <algorithm>

using namespace rg;
using namespace rgtest;

namespace {
Scene single(std::vector<Vec3> verts) {
  Scene s;
  addMaterial(s, RGB(0.5), RGB(0.0));
  s.vertices = verts;
  Face f;
  for (size_t i = 0; i < verts.size(); ++i) f.vertices.push_back(static_cast<int>(i));
  s.faces.push_back(f);
  return s;
}
double sumArea(const PatchMesh& m) { return m.totalArea(); }
} // namespace

TEST(Meshing, ConvexQuadStaysAQuad) {
  PatchMesh m = meshScene(single({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(0, 1, 0)}));
  ASSERT_EQ(m.patches.size(), 1u);
  EXPECT_EQ(m.report.quads, 1);
  EXPECT_DOUBLE_EQ(m.patches[0].area, 2.0);
  EXPECT_NEAR(m.patches[0].normal.z, 1.0, 1e-15);
}

// An L-shaped hexagon (non-convex) is triangulated by CGAL's constrained Delaunay
// triangulation into n-2 = 4 triangles, with its area (3) and orientation preserved.
TEST(Meshing, NonConvexPolygonIsTriangulated) {
  PatchMesh m = meshScene(single({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(1, 1, 0),
                                  Vec3(1, 2, 0), Vec3(0, 2, 0)}));
  EXPECT_EQ(m.report.triangulated, 1);
  EXPECT_EQ(m.patches.size(), 4u);
  EXPECT_NEAR(sumArea(m), 3.0, 1e-12);
  for (const auto& p : m.patches) {
    EXPECT_EQ(p.poly.n, 3);
    EXPECT_NEAR(p.normal.z, 1.0, 1e-12);
    EXPECT_EQ(p.sourceFace, 0);
  }
}

TEST(Meshing, ConvexPentagonIsTriangulated) {
  PatchMesh m = meshScene(single({Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2.5, 1, 0), Vec3(1, 2, 0),
                                  Vec3(-0.5, 1, 0)}));
  EXPECT_EQ(m.patches.size(), 3u);
  // Shoelace area of the pentagon: 4.
  EXPECT_NEAR(sumArea(m), 4.0, 1e-12);
}

// A non-planar quad becomes two planar triangles.
TEST(Meshing, NonPlanarQuadIsTriangulated) {
  PatchMesh m = meshScene(single({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0.3), Vec3(0, 1, 0)}));
  EXPECT_EQ(m.report.triangulated, 1);
  EXPECT_EQ(m.patches.size(), 2u);
  for (const auto& p : m.patches) EXPECT_EQ(p.poly.n, 3);
}

TEST(Meshing, DegenerateFacesAreDroppedAndCounted) {
  Scene s = single({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});
  s.vertices.push_back(Vec3(0, 0, 0));
  s.vertices.push_back(Vec3(1, 1, 1));
  s.vertices.push_back(Vec3(2, 2, 2));  // collinear with the previous two
  s.faces.push_back({{4, 5, 6}, 0, 0});
  s.faces.push_back({{0, 0, 1}, 0, 0});       // repeated vertex: 2 distinct
  s.faces.push_back({{0, 1, 1, 0}, 0, 0});    // zero area
  PatchMesh m = meshScene(s);
  EXPECT_EQ(m.report.inputFaces, 4);
  EXPECT_EQ(m.report.droppedDegenerate, 3);
  EXPECT_EQ(m.patches.size(), 1u);
}

// A scene that holds an object twice (RenderPark's hospital includes its furniture from two
// files: 35,313 of its 70,815 faces) would count the light twice and make a receiver's form
// factors sum past 1. Faces with an earlier face's vertices in the same cyclic order are dropped
// from whichever vertex they start, with vertices of their own (equal positions, not indices);
// the same vertices in reverse order (the other side of a sheet) are kept. With the start
// vertex not normalised, the copies starting elsewhere are kept and this fails.
TEST(Meshing, RepeatedFacesAreDroppedAndCounted) {
  Scene s = uniformBox(0.5, 1.0);
  const size_t n = s.faces.size();
  for (size_t f = 0; f < n; ++f) {
    std::vector<int> v;
    for (int k = 0; k < 4; ++k) {
      s.vertices.push_back(s.vertices[size_t(s.faces[f].vertices[(k + f) % 4])]);
      v.push_back(int(s.vertices.size()) - 1);
    }
    s.faces.push_back({v, s.faces[f].material, 0});
  }
  Face back = s.faces[0];
  std::reverse(back.vertices.begin(), back.vertices.end());
  s.faces.push_back(back);
  const PatchMesh m = meshScene(s);
  EXPECT_EQ(m.report.droppedDuplicate, 6);
  EXPECT_EQ(m.report.firstDuplicate, 6);
  EXPECT_EQ(m.report.firstDuplicateOf, 0);
  // The one warning text (the command line's and the filter's) names the count and both faces.
  EXPECT_EQ(duplicateFacesWarning(m.report, "face 6", "face 0"),
            "6 faces repeat an earlier face (the same vertices in the same order) and were dropped; the first, "
            "face 6, repeats face 0. An object included twice would count its light twice.");
  ASSERT_EQ(m.patches.size(), 7u);
  EXPECT_EQ(m.patches.back().sourceFace, 12);
  EXPECT_LT(glm::dot(m.patches.back().normal, m.patches[0].normal), -0.999);
  // A millimetre box 1e10 from the origin: the comparison grid (1e-9 of the diagonal) counts
  // from the box's corner, so no index overflows and no two distinct faces share a key (counted
  // from the origin, every index overflowed to the same value and five of the six faces went).
  const PatchMesh far = meshScene(uniformBox(0.5, 1.0, 1e-3, Vec3(1e10, -1e10, 1e10)));
  EXPECT_EQ(far.report.droppedDuplicate, 0);
  EXPECT_EQ(duplicateFacesWarning(far.report, "a", "b"), "");
  EXPECT_EQ(far.patches.size(), 6u);
}

TEST(Meshing, SelfIntersectingFaceIsDropped) {
  Scene s = single({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)});
  // A bow tie with unequal lobes (a symmetric one has zero net area and counts as degenerate).
  s.vertices.insert(s.vertices.end(), {Vec3(0, 0, 1), Vec3(3, 0, 1), Vec3(0, 1, 1), Vec3(1, 1, 1)});
  s.faces.push_back({{4, 5, 6, 7}, 0, 0});
  PatchMesh m = meshScene(s);
  EXPECT_EQ(m.report.droppedSelfIntersecting, 1);
  EXPECT_EQ(m.patches.size(), 1u);
}

TEST(Meshing, AllDegenerateIsAnError) {
  Scene s = single({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)});
  EXPECT_THROW(meshScene(s), Error);
  Scene empty;
  EXPECT_THROW(meshScene(empty), Error);
}

// Patch-size control: a 1x1 quad with maxEdge 0.25 gives 4x4 quads; a triangle with unit
// legs gives 4^2 = 16 triangles (its hypotenuse, sqrt 2, needs ceil(sqrt2/0.25) = 6 segments,
// so 36). Area is preserved to rounding.
TEST(Meshing, PatchSizeRefines) {
  MeshOptions o;
  o.maxEdge = 0.25;
  PatchMesh q = meshScene(single({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0)}), o);
  EXPECT_EQ(q.patches.size(), 16u);
  EXPECT_NEAR(sumArea(q), 1.0, 1e-14);
  PatchMesh t = meshScene(single({Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)}), o);
  EXPECT_EQ(t.patches.size(), 36u);
  EXPECT_NEAR(sumArea(t), 0.5, 1e-14);
  for (const auto& p : t.patches) {
    for (int k = 0; k < 3; ++k) EXPECT_LE(glm::length(p.poly.v[(k + 1) % 3] - p.poly.v[k]), 0.25 + 1e-12);
    EXPECT_NEAR(p.normal.z, 1.0, 1e-12);
  }
}

// The closed test box keeps its 6 faces and orientation at any scale and position.
TEST(Meshing, BoxAtAnyScale) {
  for (double scale : {1e-3, 1.0, 1e4}) {
    PatchMesh m = meshScene(uniformBox(0.5, 1.0, scale, Vec3(1e3 * scale)));
    ASSERT_EQ(m.patches.size(), 6u);
    EXPECT_NEAR(sumArea(m), 6 * scale * scale, 1e-9 * scale * scale);
    for (const auto& p : m.patches) {
      Vec3 c = Vec3(1e3 * scale) + Vec3(0.5 * scale);
      EXPECT_GT(glm::dot(p.normal, c - p.poly.centroid()), 0);
    }
  }
}
