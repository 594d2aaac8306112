// The closure correction (RadiosityOptions::closure): in a closed furnace, every leaf of a
// refined hierarchy must hold the exact radiance E/(1 - rho), and so must the gathered image,
// also as rho -> 1 where the hierarchical closure error is amplified by 1/(1 - rho).
#include "gather/Gather.h"
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace rg;
using namespace rgtest;

namespace {
using Closure = RadiosityOptions::Closure;

std::unique_ptr<RadiositySolver> furnace(const PatchMesh& mesh, Closure c, double tol = 1e-9,
                                        size_t steerClosurePieces = RadiosityOptions().steerClosurePieces) {
  RadiosityOptions o;
  o.eps = 3e-3;  // a refined hierarchy (hundreds to thousands of leaves), quick to solve
  o.closure = c;
  o.steerClosurePieces = steerClosurePieces;
  o.tolerance = tol;
  o.maxIterations = 2000;
  auto s = std::make_unique<RadiositySolver>(mesh, o);
  s->solve();
  return s;
}

// Largest relative deviation of a leaf's radiance from `exact`.
double worstLeaf(const RadiositySolver& s, double exact) {
  double w = 0;
  for (const Element& e : s.elements())
    if (e.isLeaf())
      for (int c = 0; c < 3; ++c) w = std::max(w, std::abs(e.L[c] - exact) / exact);
  return w;
}
}  // namespace

// With the correction, every leaf's own closure is the quadrature of exact point form factors
// that sum to 1 over the closed box (to rounding), so each leaf is E/(1 - rho) up to the solve's
// stopping error (tolerance 1e-9 on the power, times 10 for the element-wise worst case, times
// the amplification rho/(1 - rho) <= 99 of any residual: < 1e-6). Without it, the leaves inherit
// their ancestors' averaged form factors: the same hierarchy puts leaves tens of percent off at
// rho = 0.99 (that is what the test would see if the correction were lost; measured: 0.17 at
// rho = 0.5, 3.4 at rho = 0.99).
TEST(RadiosityStability, ClosureCorrectedFurnaceIsExactAtEveryLeaf) {
  const double E = 1.0;
  for (double rho : {0.5, 0.99}) {
    const PatchMesh mesh = meshScene(uniformBox(rho, E));
    const double exact = E / (1 - rho);
    const auto on = furnace(mesh, Closure::On);
    const auto off = furnace(mesh, Closure::Off);
    ASSERT_TRUE(on->stats().converged && off->stats().converged) << rho;
    ASSERT_GT(on->stats().leaves, 300) << rho;  // really refined
    ASSERT_GE(on->stats().maxLevel, 3) << rho;
    EXPECT_LT(worstLeaf(*on, exact), 1e-6) << rho;
    // The raw closure the correction divides out is far from 1, and uncorrected it shows.
    EXPECT_GT(on->stats().closureMax - on->stats().closureMin, 0.1) << rho;
    EXPECT_GT(worstLeaf(*off, exact), rho > 0.9 ? 0.2 : 0.05) << rho;
    // Corrected at the last solve alone (as past RadiosityOptions::steerClosurePieces): as exact.
    const auto last = furnace(mesh, Closure::On, 1e-9, 0);
    ASSERT_TRUE(last->stats().converged) << rho;
    EXPECT_LT(worstLeaf(*last, exact), 1e-6) << rho;
    if (getenv("RG_VERBOSE"))
      printf("rho %.2f: closure %.4f..%.4f, worst leaf on %.2e, off %.3f\n", rho, on->stats().closureMin,
             on->stats().closureMax, worstLeaf(*on, exact), worstLeaf(*off, exact));
  }
}

// The gathered image of the rho = 0.99 furnace (the default estimator, nee, reads the leaves'
// radiance after one bounce): its mean is exact within 5 standard errors of the image mean
// (pixels are independent). Uncorrected it was 138.6 for an exact 100.
TEST(RadiosityStability, HighReflectanceFurnaceGathersToTheExactMean) {
  const double rho = 0.99, E = 1.0, exact = E / (1 - rho);
  const PatchMesh mesh = meshScene(uniformBox(rho, E));
  const auto s = furnace(mesh, Closure::On, 1e-7);
  GatherOptions g;
  g.camera = lookAt(Vec3(0.5, 0.5, 0.9), Vec3(0.5, 0.5, 0.0), Vec3(0, 1, 0), 70);
  g.width = g.height = 32;
  g.spp = 8;
  Gatherer gather(*s, g);
  const Image img = gather.render();
  double sum = 0, var = 0;
  const size_t n = size_t(img.width) * size_t(img.height);
  for (size_t i = 0; i < n; ++i) {
    sum += img.rgb[3 * i];
    var += double(img.stdErr[3 * i]) * img.stdErr[3 * i];
  }
  const double mean = sum / double(n), se = std::sqrt(var) / double(n);
  EXPECT_GT(se, 0.0);
  EXPECT_NEAR(mean, exact, 5 * se + 1e-6 * exact) << "standard error " << se;
}
