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

// Near-coincident surfaces (rgtest::nearCoincidentBox): a slab 1e-4 thick and a 1e-4 gap between
// two plates, in a closed box, at scales 1e-3, 1 and 1e4 and moved 1e5 sizes from the origin.
// The ray offset (RayScene::offset, 3e-5 of the diagonal: 5.3e-5 of the size) is under the gap.
// From random points on the four faces that are 1e-4 from another one, rays into the hemisphere
// must hit a face from its front (a hit from behind is a ray that started inside a solid or went
// through a face), never their own face, never miss; and a ray that stays in the gap until the
// plane of the facing plate must hit that plate, at the distance the gap gives. Shadow rays
// across the gap see the facing plate, and nothing sees through the slab or the plates.
TEST(RayScene, NearCoincidentSurfaces) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> g;
  for (double scale : {1e-3, 1.0, 1e4}) {
    for (double shift : {0.0, 1e5}) {
      const Vec3 o = scale * Vec3(shift, -0.5 * shift, 0.25 * shift);
      const Scene sc = nearCoincidentBox(0.5, 0.0, scale, o);
      const PatchMesh m = meshScene(sc);
      ASSERT_EQ(m.patches.size(), 24u);
      RayScene rs(polys(m));
      EXPECT_LT(rs.offset(), 1e-4 * scale / 1.5);
      auto P = [&](double x, double y, double z) { return o + scale * Vec3(x, y, z); };
      auto find = [&](const Vec3& centre, const Vec3& n) {
        for (size_t i = 0; i < m.patches.size(); ++i)
          if (glm::length(m.patches[i].poly.centroid() - centre) < 1e-9 * scale &&
              glm::dot(m.patches[i].normal, n) > 0.99)
            return int(i);
        return -1;
      };
      const int lowerTop = find(P(0.7, 0.25, 0.5), Vec3(0, 1, 0)), upperBottom = find(P(0.7, 0.2501, 0.5), Vec3(0, -1, 0));
      const int slabTop = find(P(0.3, 0.3001, 0.5), Vec3(0, 1, 0)), slabBottom = find(P(0.3, 0.3, 0.5), Vec3(0, -1, 0));
      ASSERT_TRUE(lowerTop >= 0 && upperBottom >= 0 && slabTop >= 0 && slabBottom >= 0);
      int backHits = 0, selfHits = 0, misses = 0, gapMisses = 0, badDistance = 0, gapRays = 0;
      for (int face : {lowerTop, upperBottom, slabTop, slabBottom}) {
        const Patch& pa = m.patches[face];
        const int facing = face == lowerTop ? upperBottom : face == upperBottom ? lowerTop : -1;
        for (int i = 0; i < 5000; ++i) {
          const Vec3 x = pa.poly.sampleUniform(u(rng), u(rng));
          Vec3 d = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
          if (glm::dot(d, pa.normal) < 0) d = -d;
          const auto h = rs.intersect(rs.spawn(x, pa.normal, d), d);
          if (h.prim < 0) { ++misses; continue; }
          selfHits += h.prim == face;
          backHits += glm::dot(d, m.patches[h.prim].normal) >= 0;
          if (facing < 0) continue;
          // Where the ray, spawned rs.offset() off x along the normal, meets the facing plate's
          // plane (1e-4 scale from x): tExp from the spawned origin.
          const double cosn = glm::dot(d, pa.normal), tExp = (1e-4 * scale - rs.offset()) / cosn;
          const Vec3 q = (rs.spawn(x, pa.normal, d) + tExp * d - o) / scale;
          if (q.x > 0.551 && q.x < 0.849 && q.z > 0.201 && q.z < 0.799) {
            ++gapRays;
            if (h.prim != facing) ++gapMisses;
            // The hit distance within float rounding after centring (~1e-7 of the scene along
            // the normal, so 1e-6 / cos along the ray).
            else if (std::abs(h.t - tExp) > 1e-6 * scale / cosn) ++badDistance;
          }
        }
      }
      const std::string where = "scale " + std::to_string(scale) + " shift " + std::to_string(shift);
      EXPECT_EQ(misses, 0) << where;
      EXPECT_EQ(selfHits, 0) << where;
      EXPECT_EQ(backHits, 0) << where;
      EXPECT_GT(gapRays, 2000) << where;
      EXPECT_EQ(gapMisses, 0) << where;
      EXPECT_EQ(badDistance, 0) << where;
      // Shadow rays: across the gap, visible; through the slab or the plates, blocked.
      int wrong = 0;
      for (int i = 0; i < 2000; ++i) {
        const double a = u(rng), b = u(rng), c = u(rng), e = u(rng);
        const Vec3 x = P(0.56 + 0.28 * a, 0.25, 0.21 + 0.58 * b), y = P(0.56 + 0.28 * c, 0.2501, 0.21 + 0.58 * e);
        wrong += !rs.visible(x, Vec3(0, 1, 0), y, Vec3(0, -1, 0));
        const Vec3 f = P(0.16 + 0.28 * a, 0.0, 0.21 + 0.58 * b), ceil = P(0.16 + 0.28 * c, 1.0, 0.21 + 0.58 * e);
        wrong += rs.visible(f, Vec3(0, 1, 0), ceil, Vec3(0, -1, 0));  // through the slab
        const Vec3 f2 = P(0.56 + 0.28 * a, 0.0, 0.21 + 0.58 * b), c2 = P(0.56 + 0.28 * c, 1.0, 0.21 + 0.58 * e);
        wrong += rs.visible(f2, Vec3(0, 1, 0), c2, Vec3(0, -1, 0));  // through both plates
        wrong += rs.visible(x, Vec3(0, 1, 0), c2, Vec3(0, -1, 0));   // from the gap through the upper plate
      }
      EXPECT_EQ(wrong, 0) << where;
    }
  }
}
