// The linear read of L~ at a hemisphere hit (GatherOptions::Read::Linear,
// GatherKernel::enableLinearRead): it keeps each leaf's integral, stays within its corner values,
// and follows the radiance inside a leaf where the flat read gives the leaf's average.
#include "gather/Gather.h"
#include "gather/GatherKernel.h"
#include "geometry/FormFactor.h"
#include "radiosity/Radiosity.h"
#include "geometry/RayScene.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <array>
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

// Leaf i's read: at its area centroid the leaf's average (so its integral over the leaf is the
// average's), and at every corner between the least and the greatest of the average and the
// corner values it was fitted to (the limiter: never negative, never overshooting).
void expectIntegralAndLimits(const GatherKernel& read, const std::vector<std::array<RGB, 4>>& corner,
                             const Element& e, size_t i) {
  const RGB avg = read.indirectRadiance(int(i));
  EXPECT_NEAR(read.indirectAt(int(i), e.poly.centroid()).r, avg.r, 1e-12 * (1 + avg.r)) << "leaf " << i;
  double lo = avg.r, hi = avg.r;
  for (int k = 0; k < e.poly.n; ++k) {
    lo = std::min(lo, corner[i][size_t(k)].r);
    hi = std::max(hi, corner[i][size_t(k)].r);
  }
  for (int k = 0; k < e.poly.n; ++k) {
    const double v = read.indirectAt(int(i), e.poly.v[size_t(k)]).r;
    EXPECT_GE(v, lo - 1e-12 * (1 + hi)) << "leaf " << i << " corner " << k;
    EXPECT_LE(v, hi + 1e-12 * (1 + hi)) << "leaf " << i << " corner " << k;
  }
}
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
    expectIntegralAndLimits(linear, corner, el[i], i);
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

namespace {
// The floor of LampOverFloor with what makes its radiance fall off where the neighbours' corner
// values cannot see it: a low emitting wall (Le = 0.5, black, 0.1 high) standing on the floor's
// far edge z = 1, a crease, and a black plate at half the lamp's height that shadows part of the
// floor (and never the wall: a segment from the floor to the wall stays below 0.1). Nothing but
// the floor reflects, so its radiance is exactly rho (Le F_vis(y -> lamp) + 0.5 F(y -> wall)):
// the lamp's visible point form factor by 32 x 32 stratified area samples with shadow rays (the
// lamp is 0.3 away: cells of 0.006), the wall's by Lambert's formula.
struct CreaseAndShadow : LampOverFloor {
  Polygon wall;
  CreaseAndShadow() {
    const int wallM = addMaterial(scene, RGB(0.0), RGB(0.5), "wall");
    const int plateM = addMaterial(scene, RGB(0.0), RGB(0.0), "plate");
    const Vec3 in(0.5, 0.1, 0.5), up(0.35, 5, 0.4);
    addQuad(scene, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0.1, 1), Vec3(0, 0.1, 1), wallM, &in);
    addQuad(scene, Vec3(0.25, 0.15, 0.3), Vec3(0.45, 0.15, 0.3), Vec3(0.45, 0.15, 0.5), Vec3(0.25, 0.15, 0.5), plateM, &up);
    wall.n = 4;
    wall.v[0] = Vec3(0, 0, 1);  // counter-clockwise seen from the floor
    wall.v[1] = Vec3(0, 0.1, 1);
    wall.v[2] = Vec3(1, 0.1, 1);
    wall.v[3] = Vec3(1, 0, 1);
  }
  static double visibleFormFactor(const RayScene& rs, const Vec3& y, const Polygon& p) {
    const Vec3 n(0, 1, 0), np = glm::normalize(glm::cross(p.v[1] - p.v[0], p.v[2] - p.v[0]));
    const Vec3 npIn = glm::dot(np, y - p.v[0]) > 0 ? np : -np;
    const int k = 32;
    double sum = 0;
    for (int i = 0; i < k; ++i)
      for (int j = 0; j < k; ++j) {
        const Vec3 z = p.sampleUniform((i + 0.5) / k, (j + 0.5) / k);
        const Vec3 d = z - y;
        const double r2 = glm::dot(d, d), cy = glm::dot(d, n), cz = -glm::dot(d, npIn) ;
        if (!(cy > 0 && cz > 0) || !rs.visible(y, n, z, npIn)) continue;
        sum += cy * cz / (r2 * r2);
      }
    return sum * p.area() / (double(k) * k) / kPi;
  }
  double exactVisible(const RayScene& rs, const Vec3& y) const {
    return rho * (visibleFormFactor(rs, y, lamp) + 0.5 * formFactorPointPolygon(y, Vec3(0, 1, 0), wall));
  }
};
}  // namespace

// The gathered corners (GatherOptions::Read::Gathered): over 2,000 uniform points of the floor
// of CreaseAndShadow (seed 9), the RMS error of each read against the exact radiance. The
// neighbours' corner values are one-sided at the crease and smooth across the shadow's edge;
// the point gather follows both. Measured (deterministic: the solve and the corner rays are
// seeded): flat 0.00189, linear 0.000884, gathered 0.000292, 0.330 of linear; it must be below
// 0.45 of it. The faults it catches: the solver's visibility for the emitter instead of the
// corner rays (kCornerRays = 0) 0.581, the ratio inverted (centroid over corner) 4.09. And at
// every leaf's centroid the gathered read is still the leaf's average, at every corner within
// the limiter's bounds.
TEST(LinearRead, GatheredCornersFollowACreaseAndAShadow) {
  CreaseAndShadow s;
  PatchMesh mesh = meshScene(s.scene);
  RadiositySolver solver(mesh, RadiosityOptions());
  solver.solve();
  const RadiositySolution& sol = solver.solution();
  GatherKernel flat(sol, 0.1, true), linear(sol, 0.1, true), gathered(sol, 0.1, true);
  linear.enableLinearRead(false);
  gathered.enableLinearRead(true, 1);
  const auto corner = gathered.cornerRadianceByPointGather(1);
  const auto& el = solver.elements();
  std::vector<int> leaves;
  std::vector<double> cum;
  double area = 0;
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf() || sol.patchSourceFace(el[i].patch) != 0) continue;
    leaves.push_back(int(i));
    area += el[i].area;
    cum.push_back(area);
    expectIntegralAndLimits(gathered, corner, el[i], i);
  }
  ASSERT_GT(leaves.size(), 100u);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> U(0, 1);
  double eFlat = 0, eLinear = 0, eGathered = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const size_t j = size_t(std::lower_bound(cum.begin(), cum.end(), U(rng) * area) - cum.begin());
    const int leaf = leaves[std::min(j, leaves.size() - 1)];
    const Vec3 y = el[size_t(leaf)].poly.sampleUniform(U(rng), U(rng));
    const double L = s.exactVisible(sol.rayScene(), y);
    eFlat += std::pow(flat.indirectAt(leaf, y).r - L, 2);
    eLinear += std::pow(linear.indirectAt(leaf, y).r - L, 2);
    eGathered += std::pow(gathered.indirectAt(leaf, y).r - L, 2);
  }
  const double rf = std::sqrt(eFlat / n), rl = std::sqrt(eLinear / n), rgath = std::sqrt(eGathered / n);
  std::printf("RMS error of the read: flat %.3g, linear %.3g, gathered %.3g (%.3f of linear)\n", rf, rl, rgath,
              rgath / rl);
  EXPECT_LT(rgath, 0.45 * rl);
}

// The option: nee reads with gathered corners by default, linearly or flat when asked (the
// images differ); the other estimators ignore it (byte-identical images).
TEST(LinearRead, OnlyNeeReadsLinearly) {
  LampOverFloor s;
  const int wall = addMaterial(s.scene, RGB(0.7), RGB(0.0), "wall");
  const Vec3 in(0.5, 0.2, 0.5);
  addQuad(s.scene, Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0.6, 1), Vec3(0, 0.6, 1), wall, &in);
  PatchMesh mesh = meshScene(s.scene);
  RadiositySolver solver(mesh, RadiosityOptions());
  solver.solve();
  GatherOptions o;
  EXPECT_EQ(o.read, GatherOptions::Read::Gathered);
  o.width = o.height = 16;
  o.spp = 4;
  o.camera = lookAt(Vec3(0.5, 0.5, -0.8), Vec3(0.5, 0.1, 0.6), Vec3(0, 1, 0), 60);
  for (const char* e : {"nee", "links", "mis", "hemisphere"}) {
    o.estimator = e;
    Image img[3];
    const GatherOptions::Read reads[3] = {GatherOptions::Read::Gathered, GatherOptions::Read::Linear,
                                          GatherOptions::Read::Flat};
    for (int r = 0; r < 3; ++r) {
      o.read = reads[r];
      img[r] = Gatherer(solver, o).render();
    }
    for (int r = 1; r < 3; ++r) {
      ASSERT_EQ(img[0].rgb.size(), img[r].rgb.size());
      size_t differ = 0;
      for (size_t i = 0; i < img[0].rgb.size(); ++i) differ += img[0].rgb[i] != img[r].rgb[i];
      if (std::string(e) == "nee")
        EXPECT_GT(differ, img[0].rgb.size() / 4) << e << " read " << r;
      else
        EXPECT_EQ(differ, 0u) << e << " read " << r;
    }
  }
}
