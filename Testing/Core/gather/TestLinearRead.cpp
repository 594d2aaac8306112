// The linear read of L~ at a hemisphere hit (GatherOptions::Read::Linear,
// GatherKernel::enableLinearRead): it keeps each leaf's integral, stays within its corner values,
// and follows the radiance inside a leaf where the flat read gives the leaf's average.
#include "gather/Gather.h"
#include "gather/GatherKernel.h"
#include "geometry/FormFactor.h"
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <random>

using namespace rg;
using namespace rgtest;

namespace {
// A 0.2 x 0.2 lamp (Le = 1, facing down) 0.3 above the centre of a unit floor (rho = 0.5), and
// nothing else: the floor's radiance at y is exactly rho Le F(y -> lamp), the point form factor.
struct LampOverFloor {
  Scene scene;
  Polygon lamp;
  double rho = 0.5;
  LampOverFloor() {
    const int lampM = addMaterial(scene, RGB(0.0), RGB(1.0), "lamp");
    const int floorM = addMaterial(scene, RGB(rho), RGB(0.0), "floor");
    const Vec3 up(0.5, 5, 0.5), down(0.5, -5, 0.5);
    addQuad(scene, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 1), Vec3(0, 0, 1), floorM, &up);
    addQuad(scene, Vec3(0.4, 0.3, 0.4), Vec3(0.6, 0.3, 0.4), Vec3(0.6, 0.3, 0.6), Vec3(0.4, 0.3, 0.6), lampM, &down);
    lamp.n = 4;
    lamp.v[0] = Vec3(0.4, 0.3, 0.4);
    lamp.v[1] = Vec3(0.6, 0.3, 0.4);
    lamp.v[2] = Vec3(0.6, 0.3, 0.6);
    lamp.v[3] = Vec3(0.4, 0.3, 0.6);
  }
  double exact(const Vec3& y) const { return rho * formFactorPointPolygon(y, Vec3(0, 1, 0), lamp); }
};
}  // namespace

// Over 4,000 uniform points of the floor's leaves (seed 5): the flat read's RMS error against the
// exact radiance is the within-leaf variation of a piecewise-constant solution; the linear read
// removes most of it where the radiance is smooth (measured: 0.246 of the flat error at the
// default eps; the solve is deterministic here, every link being fully visible), so at most 0.6
// of it. A reversed gradient fails (measured 1.87 of the flat error), and so does a linear term
// about a vertex instead of the area centroid (the centroid check). At each leaf's area
// centroid the linear read is the leaf's average (so its integral over the leaf is the
// average's), and at every corner it lies between the least and the greatest of the leaf's
// average and its corner values: the limiter, and so never negative.
TEST(LinearRead, FollowsTheRadianceWithinALeafAndKeepsItsIntegral) {
  LampOverFloor s;
  MeshOptions mo;
  mo.maxEdge = 0;
  PatchMesh mesh = meshScene(s.scene, mo);
  RadiosityOptions o;
  RadiositySolver solver(mesh, o);
  solver.solve();
  GatherKernel flat(solver.solution(), 0.1, true), linear(solver.solution(), 0.1, true);
  linear.enableLinearRead();
  const auto& el = solver.elements();
  const auto corner = linear.cornerRadiance(true);
  std::vector<int> leaves;
  std::vector<double> cum;
  double area = 0;
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf() || solver.solution().patchSourceFace(el[i].patch) != 0) continue;
    leaves.push_back(int(i));
    area += el[i].area;
    cum.push_back(area);
    const RGB avg = flat.indirectRadiance(int(i));
    const RGB atCentre = linear.indirectAt(int(i), el[i].poly.centroid());
    EXPECT_NEAR(atCentre.r, avg.r, 1e-12 * (1 + avg.r)) << "leaf " << i;
    double lo = avg.r, hi = avg.r;
    for (int k = 0; k < el[i].poly.n; ++k) {
      lo = std::min(lo, corner[i][size_t(k)].r);
      hi = std::max(hi, corner[i][size_t(k)].r);
    }
    for (int k = 0; k < el[i].poly.n; ++k) {
      const double v = linear.indirectAt(int(i), el[i].poly.v[size_t(k)]).r;
      EXPECT_GE(v, lo - 1e-12 * (1 + hi)) << "leaf " << i << " corner " << k;
      EXPECT_LE(v, hi + 1e-12 * (1 + hi)) << "leaf " << i << " corner " << k;
    }
  }
  ASSERT_GT(leaves.size(), 100u);  // refined under the lamp
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> U(0, 1);
  double eFlat = 0, eLinear = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const size_t j = size_t(std::lower_bound(cum.begin(), cum.end(), U(rng) * area) - cum.begin());
    const int leaf = leaves[std::min(j, leaves.size() - 1)];
    const Vec3 y = el[size_t(leaf)].poly.sampleUniform(U(rng), U(rng));
    const double L = s.exact(y);
    eFlat += std::pow(flat.indirectAt(leaf, y).r - L, 2);
    eLinear += std::pow(linear.indirectAt(leaf, y).r - L, 2);
  }
  const double ratio = std::sqrt(eLinear / eFlat);
  std::printf("linear read: RMS error %.3g of the flat read's %.3g (ratio %.3f)\n", std::sqrt(eLinear / n),
              std::sqrt(eFlat / n), ratio);
  EXPECT_LT(ratio, 0.6);
}

// The option: nee reads linearly by default and flat when asked (the images differ); the other
// estimators ignore it (byte-identical images).
TEST(LinearRead, OnlyNeeReadsLinearly) {
  LampOverFloor s;
  const int wall = addMaterial(s.scene, RGB(0.7), RGB(0.0), "wall");
  const Vec3 in(0.5, 0.2, 0.5);
  addQuad(s.scene, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0.6, 1), Vec3(0, 0.6, 1), wall, &in);
  PatchMesh mesh = meshScene(s.scene);
  RadiositySolver solver(mesh, RadiosityOptions());
  solver.solve();
  GatherOptions o;
  EXPECT_EQ(o.read, GatherOptions::Read::Linear);
  o.width = o.height = 16;
  o.spp = 4;
  o.camera = lookAt(Vec3(0.5, 0.5, -0.8), Vec3(0.5, 0.1, 0.6), Vec3(0, 1, 0), 60);
  for (const char* e : {"nee", "links", "mis", "hemisphere"}) {
    o.estimator = e;
    o.read = GatherOptions::Read::Linear;
    const Image a = Gatherer(solver, o).render();
    o.read = GatherOptions::Read::Flat;
    const Image b = Gatherer(solver, o).render();
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    size_t differ = 0;
    for (size_t i = 0; i < a.rgb.size(); ++i) differ += a.rgb[i] != b.rgb[i];
    if (std::string(e) == "nee")
      EXPECT_GT(differ, a.rgb.size() / 4) << e;
    else
      EXPECT_EQ(differ, 0u) << e;
  }
}
