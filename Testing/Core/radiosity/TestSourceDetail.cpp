// Source detail (RadiosityOptions::sourceDetail): the solver's gather at every leaf, over its
// links, must be what rays gather from the same solution's leaves. A link that carries its
// source's area average misses how its receiver weighs the source's parts (most where they are
// nearest), and where the radiance varies with that weight the solution is off one way.
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "geometry/RayScene.h"
#include "sampling/Sampling.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace rg;

namespace {
struct GatherRatio {
  double ratio = 0;  ///< area-weighted sum of the links' gather over the rays'
  double se = 0;     ///< the ratio's standard error from the rays' sampling
};

// Over every leaf that does not emit: the links' gather from sources that do not emit
// (leafGather, channels summed; the lamps' light is exact on its own and would swamp the rays'
// variance) and a ray gather of the solution itself: from a 4 x 4 jittered grid of points on
// the leaf, 256 cosine-distributed rays each, each reading the radiance of the leaf it hits on
// its front side (0 on a back side, a miss or an emitter). Their area-weighted sums, and the
// ratio's standard error from the per-leaf sample variances. The ray gather integrates the solution's piecewise-constant field
// exactly in expectation; what the links carry should equal it.
GatherRatio linksOverRays(const RadiositySolver& s, uint64_t seed) {
  const auto& el = s.elements();
  const RayScene& rs = s.rayScene();
  std::vector<int> leaves;
  for (int e = 0; e < int(el.size()); ++e)
    if (el[size_t(e)].isLeaf() && el[size_t(e)].Le.maxc() == 0) leaves.push_back(e);
  std::vector<double> links(leaves.size()), rays(leaves.size()), var(leaves.size());
  constexpr int kGrid = 4, kDirs = 256, kN = kGrid * kGrid * kDirs;
  tbb::parallel_for(0, int(leaves.size()), [&](int i) {
    const int e = leaves[size_t(i)];
    const Element& leaf = el[size_t(e)];
    std::mt19937_64 rng(seed * 1000003u + uint64_t(e));
    std::uniform_real_distribution<double> U(0, 1);
    const Vec3 n = leaf.normal;
    Vec3 t, b;
    makeFrame(n, t, b);
    double sum = 0, sum2 = 0;
    for (int a = 0; a < kGrid; ++a)
      for (int c = 0; c < kGrid; ++c) {
        const Vec3 x = leaf.poly.sampleUniform((a + U(rng)) / kGrid, (c + U(rng)) / kGrid);
        for (int k = 0; k < kDirs; ++k) {
          const Vec3 lw = sampleCosineHemisphere(U(rng), U(rng));
          const Vec3 w = glm::normalize(t * lw.x + b * lw.y + n * lw.z);
          const RayScene::Hit h = rs.intersect(rs.spawn(x, n, w), w);
          double L = 0;
          if (h.prim >= 0 && glm::dot(el[size_t(h.prim)].normal, w) < 0 && el[size_t(h.prim)].Le.maxc() == 0)
            L = el[size_t(s.solution().locateLeaf(h.prim, h.p))].L.sum();
          sum += L;
          sum2 += L * L;
        }
      }
    rays[size_t(i)] = sum / kN;
    var[size_t(i)] = std::max(0.0, sum2 / kN - rays[size_t(i)] * rays[size_t(i)]) / (kN - 1);
    links[size_t(i)] = s.leafGather(e, false).sum();
  });
  double sl = 0, sr = 0, v = 0;
  for (size_t i = 0; i < leaves.size(); ++i) {
    const double A = el[size_t(leaves[i])].area;
    sl += A * links[i];
    sr += A * rays[i];
    v += A * A * var[i];
  }
  return {sl / sr, sl / sr * std::sqrt(v) / sr};
}
}  // namespace

// On the Cornell box and the occluded room at the default eps, the links' gather over all leaves
// is the rays' within 0.2% plus 4 standard errors (0.03% and 0.01%): 0.2% bounds what the detail
// itself leaves (measured 2026-12-24: 1.00004 and 1.00185; weighing occlusion, with a ray to
// each part, moved them by under 0.02%, and never cutting the descent by 0.01%, so the room's
// leftover is neither). Without the detail 0.99429 and 0.99714, which fail: that loss is what
// made every one-bounce image 0.37-0.41% darker than Mitsuba's.
TEST(SourceDetail, LinksGatherWhatRaysGatherFromTheSameSolution) {
  using SD = RadiosityOptions::SourceDetail;
  for (const char* name : {"cornell_box", "occluded_room"}) {
    const PatchMesh mesh = meshScene(loadScene(std::string(RG_DATA_DIR "/") + name + ".obj"));
    for (SD sd : {SD::On, SD::Off}) {
      RadiosityOptions o;
      o.sourceDetail = sd;
      RadiositySolver s(mesh, o);
      s.solve();
      ASSERT_TRUE(s.stats().converged) << name;
      const GatherRatio g = linksOverRays(s, 7);
      std::printf("%s, source detail %s: links / rays %.5f +- %.5f, detail %+.3f%% of the power in %.3f s\n", name,
                  sd == SD::On ? "on" : "off", g.ratio, g.se, 100 * s.stats().sourceDetailChange,
                  s.stats().timeSourceDetail);
      if (sd == SD::On)
        EXPECT_NEAR(g.ratio, 1.0, 2e-3 + 4 * g.se) << name;
      else
        EXPECT_LT(g.ratio, 1.0 - 2e-3 - 4 * g.se) << name << ": without the detail the links gather less";
    }
  }
}
