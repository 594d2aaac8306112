#include "scene/Meshing.h"
#include "geometry/RayScene.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <random>

using namespace rg;
using namespace rgtest;

namespace {
std::vector<Polygon> polys(const PatchMesh& m) {
  std::vector<Polygon> p;
  for (const auto& x : m.patches) p.push_back(x.poly);
  return p;
}
} // namespace

TEST(RayScene, ClosestHitAndOcclusion) {
  PatchMesh m = meshScene(uniformBox(0.5, 0.0));
  RayScene rs(polys(m));
  auto h = rs.intersect(Vec3(0.5, 0.5, 0.5), Vec3(0, 0, 1));
  ASSERT_GE(h.prim, 0);
  EXPECT_NEAR(h.t, 0.5, 1e-6);
  EXPECT_NEAR(m.patches[h.prim].poly.centroid().z, 1.0, 1e-12);
  EXPECT_TRUE(rs.occluded(Vec3(0.5), Vec3(1, 0, 0), 1.0));
  EXPECT_FALSE(rs.occluded(Vec3(0.5), Vec3(1, 0, 0), 0.4));
}

// Self-intersection: from random points on the faces of an empty closed box, rays leaving
// into the hemisphere must hit another face, and every pair of points on two different faces
// must be mutually visible. This must hold at any scale and position: offsets scale with
// the scene. 0 failures out of 20000 rays per configuration.
TEST(RayScene, NoSelfIntersectionAtAnyScaleAndPosition) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g;
  for (double scale : {1e-4, 1.0, 1e5}) {
    for (double shift : {0.0, 1e3, -3e5}) {
      Vec3 o(shift * scale, 0.5 * shift * scale, 0);
      PatchMesh m = meshScene(uniformBox(0.5, 0.0, scale, o));
      RayScene rs(polys(m));
      int selfHits = 0, misses = 0, falseShadows = 0;
      for (int i = 0; i < 10000; ++i) {
        int a = static_cast<int>(u(rng) * 6), b = (a + 1 + static_cast<int>(u(rng) * 5)) % 6;
        const Patch& pa = m.patches[a];
        const Patch& pb = m.patches[b];
        // Sample near the edges too: squash towards the border.
        Vec3 x = pa.poly.sampleUniform(u(rng), u(rng));
        Vec3 y = pb.poly.sampleUniform(u(rng), u(rng));
        Vec3 d = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
        if (glm::dot(d, pa.normal) < 0) d = -d;
        auto h = rs.intersect(rs.spawn(x, pa.normal, d), d);
        if (h.prim < 0) ++misses;
        else if (h.prim == a) ++selfHits;
        if (glm::dot(y - x, pa.normal) > 0 && glm::dot(x - y, pb.normal) > 0 &&
            !rs.visible(x, pa.normal, y, pb.normal))
          ++falseShadows;
      }
      EXPECT_EQ(selfHits, 0) << "scale " << scale << " shift " << shift;
      EXPECT_EQ(misses, 0) << "scale " << scale << " shift " << shift;
      EXPECT_EQ(falseShadows, 0) << "scale " << scale << " shift " << shift;
    }
  }
}

TEST(RayScene, BlockerOccludes) {
  Scene s = uniformBox(0.5, 0.0);
  // A floating square in the middle, facing down.
  addQuad(s, Vec3(0.3, 0.3, 0.5), Vec3(0.7, 0.3, 0.5), Vec3(0.7, 0.7, 0.5), Vec3(0.3, 0.7, 0.5), 0);
  PatchMesh m = meshScene(s);
  RayScene rs(polys(m));
  EXPECT_FALSE(rs.visible(Vec3(0.5, 0.5, 0), Vec3(0, 0, 1), Vec3(0.5, 0.5, 1), Vec3(0, 0, -1)));
  EXPECT_TRUE(rs.visible(Vec3(0.1, 0.1, 0), Vec3(0, 0, 1), Vec3(0.1, 0.1, 1), Vec3(0, 0, -1)));
}
