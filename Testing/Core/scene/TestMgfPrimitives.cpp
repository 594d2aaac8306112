// The tessellations of MGF's curved primitives (scene/MgfPrimitives.h), on their own: the closed
// ones (sphere, torus) are closed, every face faces the side it should, and a negative radius
// turns them all. (TestMgf.cpp checks their areas through the reader.)
#include "scene/MgfPrimitives.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace rg;

namespace {
// Twice the vector area of a polygon (Newell).
Vec3 newell(const LocalMesh& m, const std::vector<int>& f) {
  Vec3 n(0.0);
  for (size_t i = 0; i < f.size(); ++i) n += glm::cross(m.points[size_t(f[i])], m.points[size_t(f[(i + 1) % f.size()])]);
  return n;
}
Vec3 centroid(const LocalMesh& m, const std::vector<int>& f) {
  Vec3 c(0.0);
  for (int i : f) c += m.points[size_t(i)];
  return c / double(f.size());
}
// The surface's vector area (0 for a closed one) relative to its area, how many faces have an
// area, and how many of those face towards `away(centroid)` (a direction the face should turn
// from: its normal's dot with it < 0).
struct Check {
  double closure = 0;
  int facingWrong = 0, faces = 0;
};
template <class Away> Check check(const LocalMesh& m, Away&& away) {
  Vec3 sum(0.0);
  double area = 0;
  Check c;
  for (const auto& f : m.faces) {
    const Vec3 n = newell(m, f);
    if (glm::length(n) < 1e-14) continue;
    sum += n;
    area += glm::length(n);
    ++c.faces;
    if (glm::dot(n, away(centroid(m, f))) < 0) ++c.facingWrong;
  }
  c.closure = glm::length(sum) / area;
  return c;
}
}  // namespace

TEST(MgfPrimitiveMeshes, SphereIsClosedAndFacesOut) {
  const Vec3 c(1, -2, 3);
  for (int seg : {4, 8, 32}) {
    const Check out = check(tessellateSphere(c, 2.0, seg), [&](const Vec3& p) { return p - c; });
    EXPECT_LT(out.closure, 1e-12) << seg;
    EXPECT_EQ(out.facingWrong, 0) << seg;
    // Every face has an area: the pole quads, which repeat the pole's point, are triangles.
    EXPECT_EQ(out.faces, seg * (seg / 2)) << seg;
    const Check in = check(tessellateSphere(c, -2.0, seg), [&](const Vec3& p) { return c - p; });
    EXPECT_EQ(in.facingWrong, 0) << seg;
  }
}

TEST(MgfPrimitiveMeshes, TorusIsClosedAndFacesAwayFromItsCore) {
  const Vec3 c(0, 0, 1), w(0, 0, 1);
  Vec3 u, v;
  axesAround(w, u, v);
  EXPECT_NEAR(glm::dot(glm::cross(u, v), w), 1.0, 1e-12);
  // The nearest point of the tube's core circle (radius 2) to p.
  auto core = [&](const Vec3& p) {
    Vec3 r = p - c - glm::dot(p - c, w) * w;
    return c + 2.0 * r / glm::length(r);
  };
  // (From 8 segments on: at 4 a face spans a quarter of the tube, and its centroid is no longer
  // on the side of the core its normal points to.)
  for (int seg : {8, 16, 32}) {
    const LocalMesh m = tessellateTorus(c, w, u, v, 1.5, 2.5, false, seg);
    EXPECT_EQ(m.faces.size(), size_t(seg * seg));
    const Check out = check(m, [&](const Vec3& p) { return p - core(p); });
    EXPECT_LT(out.closure, 1e-12) << seg;
    EXPECT_EQ(out.facingWrong, 0) << seg;
    const Check in = check(tessellateTorus(c, w, u, v, -1.5, -2.5, true, seg), [&](const Vec3& p) { return core(p) - p; });
    EXPECT_EQ(in.facingWrong, 0) << seg;
  }
}

TEST(MgfPrimitiveMeshes, FrustumAndRingFaceTheirWay) {
  const Vec3 p1(0, 0, 0), p2(0, 0, 3);
  Vec3 u, v;
  axesAround(Vec3(0, 0, 1), u, v);
  auto radial = [](const Vec3& p) { return Vec3(p.x, p.y, 0); };
  EXPECT_EQ(check(tessellateFrustum(p1, 1.0, p2, 0.5, u, v, 12), radial).facingWrong, 0);
  EXPECT_EQ(check(tessellateFrustum(p1, 1.0, p2, 0.0, u, v, 12), radial).facingWrong, 0);  // a cone to its apex
  EXPECT_EQ(check(tessellateFrustum(p1, -1.0, p2, -1.0, u, v, 12), [&](const Vec3& p) { return -radial(p); })
                .facingWrong,
            0);
  // A ring faces u x v (here +z); the annulus's and the disc's faces all do.
  for (double rmin : {0.0, 0.5}) {
    const LocalMesh r = tessellateRing(Vec3(0.0), u, v, rmin, 1.0, 12);
    EXPECT_EQ(r.faces.size(), 12u);
    EXPECT_EQ(check(r, [](const Vec3&) { return Vec3(0, 0, 1); }).facingWrong, 0) << rmin;
  }
}
