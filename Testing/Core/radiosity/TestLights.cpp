// Hard lights stay stable (issue 10): a tiny bright emitter (1e-6 of the scene's area), an
// emitter seen only at grazing angles, and a thousand small emitters. Each scene is a closed
// unit box of reflectance rho whose ceiling is a grid of tiles, some of them emitting, so that
// nothing hides behind an emitter: at equilibrium every watt emitted is absorbed, and the total
// exitance is P_emitted / (1 - rho) whatever the emitters' shape and placement. The solution
// must be finite and non-negative and must meet that balance within rho / (1 - rho) times the
// column-closure defect of order-3 quadrature next to shared edges (< 1e-2, as measured by
// Radiosity.FurnaceUnevenEmissionMean): 1e-2 at rho = 0.5. Measured (closure correction on):
// tiny 0.995, its big twin 0.995, grazing 1.003, a thousand 0.990 of the exact value; with the
// closure correction weighting all sources alike, the grazing strip came out at 0.945.
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <vector>

using namespace rg;
using namespace rgtest;

namespace {

// The unit box with its ceiling (y = 1) cut at the x and z positions `cuts` (including 0 and
// 1) into tiles; tile (i, j) emits Le(i, j) (0: not an emitter).
Scene tiledBox(double rho, const std::vector<double>& xs, const std::vector<double>& zs,
               const std::function<double(int, int)>& Le) {
  Scene s;
  const int wall = addMaterial(s, RGB(rho), RGB(0.0));
  const Vec3 c(0.5, 0.5, 0.5);
  auto P = [](double x, double y, double z) { return Vec3(x, y, z); };
  addQuad(s, P(0, 0, 0), P(0, 0, 1), P(0, 1, 1), P(0, 1, 0), wall, &c);
  addQuad(s, P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1), wall, &c);
  addQuad(s, P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1), wall, &c);
  addQuad(s, P(0, 0, 0), P(0, 1, 0), P(1, 1, 0), P(1, 0, 0), wall, &c);
  addQuad(s, P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1), wall, &c);
  std::vector<int> lamp;  // one material per distinct emission
  for (size_t i = 0; i + 1 < xs.size(); ++i)
    for (size_t j = 0; j + 1 < zs.size(); ++j) {
      const double le = Le(int(i), int(j));
      const int m = le > 0 ? addMaterial(s, RGB(rho), RGB(le)) : wall;
      addQuad(s, P(xs[i], 1, zs[j]), P(xs[i + 1], 1, zs[j]), P(xs[i + 1], 1, zs[j + 1]), P(xs[i], 1, zs[j + 1]), m, &c);
    }
  return s;
}

struct Balance {
  double emitted = 0, total = 0;
};

Balance solveAndCheck(const Scene& scene, const char* what) {
  const PatchMesh mesh = meshScene(scene);
  RadiosityOptions o;
  o.tolerance = 1e-8;
  if (getenv("RG_CLOSURE_OFF")) o.closure = RadiosityOptions::Closure::Off;
  if (getenv("RG_EPS")) o.eps = atof(getenv("RG_EPS"));
  if (getenv("RG_QUAD")) o.quadOrder = atoi(getenv("RG_QUAD"));
  if (getenv("RG_SOURCE_DETAIL_OFF")) o.sourceDetail = RadiosityOptions::SourceDetail::Off;
  RadiositySolver s(mesh, o);
  s.solve();
  EXPECT_TRUE(s.stats().converged) << what;
  for (const Element& e : s.elements())
    for (int c = 0; c < 3; ++c) {
      EXPECT_TRUE(std::isfinite(e.L[c]) && e.L[c] >= 0) << what;
      if (!(std::isfinite(e.L[c]) && e.L[c] >= 0)) return {};
    }
  if (getenv("RG_VERBOSE"))
    printf("%s: %d patches, %d leaves, %d links, closure %.3f..%.3f, total %.6g emitted %.6g -> ratio %.5f\n", what,
           s.stats().patches, s.stats().leaves, s.stats().links, s.stats().closureMin, s.stats().closureMax,
           s.stats().totalPower, s.stats().emittedPower, s.stats().totalPower * 0.5 / s.stats().emittedPower);
  return {s.stats().emittedPower, s.stats().totalPower};
}

// defect: the column-closure defect allowed (1e-2 from the quadrature; clustered solves add the
// 0.6% by which their reflected power may differ from all pairs, Clustering.AgreesWithAllPairs).
void expectBalanced(const Balance& b, double rho, const char* what, double defect = 1e-2) {
  ASSERT_GT(b.emitted, 0) << what;
  const double expect = b.emitted / (1 - rho);
  EXPECT_NEAR(b.total, expect, rho / (1 - rho) * defect * expect) << what;
}
}  // namespace

// A tiny emitter of 1e-6 of the scene's area (a square of side 2.45e-3 in the ceiling's middle,
// between tiles of aspect ratio 200), with the same power as one of 0.04 of the ceiling.
TEST(RadiosityStability, TinyBrightEmitter) {
  const double rho = 0.5, area = 6e-6, side = std::sqrt(area), P = 1.0;
  const std::vector<double> cut = {0, 0.5 - side / 2, 0.5 + side / 2, 1};
  const Scene tiny = tiledBox(rho, cut, cut, [&](int i, int j) { return i == 1 && j == 1 ? P / (kPi * area) : 0; });
  const Balance b = solveAndCheck(tiny, "tiny");
  expectBalanced(b, rho, "tiny");
  const std::vector<double> big = {0, 0.4, 0.6, 1};
  const Balance c = solveAndCheck(tiledBox(rho, big, big, [&](int i, int j) { return i == 1 && j == 1 ? P / (kPi * 0.04) : 0; }), "big");
  expectBalanced(c, rho, "big");
  EXPECT_NEAR(b.emitted, c.emitted, 1e-9 * c.emitted);  // the same power, as built
}

// An emitter seen only at grazing angles: a thin strip (1e-3 wide) along the ceiling's edge,
// where the wall below it sees it edge-on and the floor sees it at a grazing angle.
TEST(RadiosityStability, GrazingEmitter) {
  const double rho = 0.5;
  const std::vector<double> xs = {0, 1e-3, 1}, zs = {0, 1};
  const Balance b = solveAndCheck(tiledBox(rho, xs, zs, [](int i, int) { return i == 0 ? 1e3 : 0; }), "grazing");
  expectBalanced(b, rho, "grazing");
}

// A thousand small emitters: a 50 x 40 ceiling with every other tile emitting (2,005 patches,
// so the solve is clustered, and every emitter is a patch of its own).
TEST(RadiosityStability, AThousandSmallEmitters) {
  const double rho = 0.5;
  std::vector<double> xs, zs;
  for (int i = 0; i <= 50; ++i) xs.push_back(i / 50.0);
  for (int j = 0; j <= 40; ++j) zs.push_back(j / 40.0);
  const Balance b = solveAndCheck(tiledBox(rho, xs, zs, [](int i, int j) { return (i + j) % 2 == 0 ? 10.0 : 0; }), "1000");
  expectBalanced(b, rho, "1000", 1e-2 + 6e-3);
}
