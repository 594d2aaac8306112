#include "geometry/FormFactor.h"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace rg;

namespace {
Polygon quad(Vec3 a, Vec3 b, Vec3 c, Vec3 d) {
  Polygon p;
  p.n = 4;
  p.v = {a, b, c, d};
  return p;
}

// F(receiver -> source) by adaptive Gauss quadrature over the receiver (a quad): a cell is
// split into 4 while the order-8 rule on it and on its 4 children differ by more than
// tol * area. This resolves the logarithmic singularity of the point form factor along an
// edge shared with the source, and its sharper corners.
double adaptiveIntegral(const Polygon& r, const Polygon& s, double tol, int depth, double whole) {
  auto at = [&](double u, double v) {
    return (1 - u) * (1 - v) * r.v[0] + u * (1 - v) * r.v[1] + u * v * r.v[2] + (1 - u) * v * r.v[3];
  };
  Polygon c[4];
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      c[2 * j + i] = quad(at(0.5 * i, 0.5 * j), at(0.5 * i + 0.5, 0.5 * j), at(0.5 * i + 0.5, 0.5 * j + 0.5),
                          at(0.5 * i, 0.5 * j + 0.5));
  double parts[4], sum = 0;
  for (int k = 0; k < 4; ++k) sum += parts[k] = c[k].area() * formFactorPolygonPolygon(c[k], s, 8);
  if (depth >= 30 || std::abs(sum - whole) <= tol * r.area()) return sum;
  double acc = 0;
  for (int k = 0; k < 4; ++k) acc += adaptiveIntegral(c[k], s, tol, depth + 1, parts[k]);
  return acc;
}
double gradedFF(const Polygon& r, const Polygon& s) {
  return adaptiveIntegral(r, s, 1e-10, 0, r.area() * formFactorPolygonPolygon(r, s, 8)) / r.area();
}
} // namespace

// Two parallel unit squares, one above the other at distance 1: F = 0.199825 (tabulated to
// 6 digits, so rounding error <= 5e-7). The integrand is smooth on the receiver, so Gauss
// order 8 is accurate to far better than that.
TEST(FormFactor, ParallelUnitSquares) {
  Polygon r = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));       // normal +z
  Polygon s = quad(Vec3(0, 0, 1), Vec3(0, 1, 1), Vec3(1, 1, 1), Vec3(1, 0, 1));       // normal -z
  EXPECT_NEAR(formFactorPolygonPolygon(r, s, 8), 0.199825, 1e-6);
  EXPECT_NEAR(formFactorPolygonPolygon(s, r, 8), 0.199825, 1e-6);
}

// Two perpendicular unit squares sharing an edge: F = 0.200044 (6 digits). The receiver
// quadrature is graded towards the shared edge, where the point form factor has a
// logarithmic singularity.
TEST(FormFactor, PerpendicularUnitSquaresSharingAnEdge) {
  // receiver: floor z=0, normal +z; source: wall x=0, normal +x; shared edge x=0,z=0.
  Polygon r = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));
  Polygon s = quad(Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 1, 1), Vec3(0, 0, 1));
  // gradedFF grades towards r.v0-r.v3, which is the x=0 edge.
  EXPECT_NEAR(gradedFF(r, s), 0.200044, 1e-6);
}

// Lambert's contour formula: a point at height 1 below the centre of a parallel unit square:
// F = 0.239456 (6 digits). The formula is exact, so only rounding of the table counts.
TEST(FormFactor, PointToParallelSquareLambert) {
  Polygon s = quad(Vec3(-0.5, -0.5, 1), Vec3(-0.5, 0.5, 1), Vec3(0.5, 0.5, 1), Vec3(0.5, -0.5, 1));
  EXPECT_NEAR(formFactorPointPolygon(Vec3(0, 0, 0), Vec3(0, 0, 1), s), 0.239456, 1e-6);
  // Seen from behind, or facing away, it is zero (one-sided surfaces).
  EXPECT_EQ(formFactorPointPolygon(Vec3(0, 0, 2), Vec3(0, 0, -1), s), 0.0);
  EXPECT_EQ(formFactorPointPolygon(Vec3(0, 0, 0), Vec3(0, 0, -1), s), 0.0);
}

// Closure in the unit cube, for a face seen from the inside: the point form factors to the
// five other faces sum to 1 at every point (the contour formula is exact, so only rounding:
// 1e-12), and the face-to-face form factors satisfy F_opp + 4 F_adj = 1 (quadrature graded
// adaptively: error < 1e-7 each, so < 5e-7 in the sum).
TEST(FormFactor, CubeClosure) {
  Polygon floor = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));  // +z
  Polygon faces[5] = {
      quad(Vec3(0, 0, 1), Vec3(0, 1, 1), Vec3(1, 1, 1), Vec3(1, 0, 1)),  // top, -z
      quad(Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 1, 1), Vec3(0, 0, 1)),  // x=0, +x
      quad(Vec3(1, 0, 0), Vec3(1, 0, 1), Vec3(1, 1, 1), Vec3(1, 1, 0)),  // x=1, -x
      quad(Vec3(0, 0, 0), Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(1, 0, 0)),  // y=0, +y
      quad(Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 1, 1)),  // y=1, -y
  };
  for (const auto& f : faces) ASSERT_GT(glm::dot(f.normal(), Vec3(0.5) - f.centroid()), 0);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000; ++i) {
    Vec3 x(u(rng), u(rng), 0);
    double sum = 0;
    for (const auto& f : faces) sum += formFactorPointPolygon(x, Vec3(0, 0, 1), f);
    ASSERT_NEAR(sum, 1.0, 1e-12);
  }
  const double fOpp = formFactorPolygonPolygon(floor, faces[0], 8);
  // Rotate the floor so that gradedFF grades towards the edge it shares with each wall.
  const double fAdj = gradedFF(floor, faces[1]);  // floor.v0-v3 is the x=0 edge
  EXPECT_NEAR(fOpp + 4 * fAdj, 1.0, 5e-7);
}

// The Gauss rule integrates the area exactly, for triangles and quads.
TEST(FormFactor, GaussWeightsSumToArea) {
  Polygon t;
  t.n = 3;
  t.v[0] = Vec3(0, 0, 0); t.v[1] = Vec3(2, 0.1, 0); t.v[2] = Vec3(0.3, 1.5, 0.2);
  Polygon q = quad(Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(2.5, 1, 0), Vec3(0.2, 2, 0));
  std::vector<QuadPoint> pts;
  for (int o = 1; o <= 8; ++o) {
    gaussPoints(t, o, pts);
    double w = 0;
    for (auto& p : pts) w += p.w;
    EXPECT_NEAR(w, t.area(), 1e-13);
    gaussPoints(q, o, pts);
    w = 0;
    for (auto& p : pts) w += p.w;
    EXPECT_NEAR(w, q.area(), 1e-13);
  }
}

// A source partly behind the receiving point's tangent plane is clipped: the lower half of a
// vertical square straddling the receiver's plane contributes nothing, so its form factor
// equals that of its upper half (exact formula: rounding only).
TEST(FormFactor, ClippingAtTheHorizon) {
  Vec3 x(0, 0, 0), n(0, 0, 1);
  Polygon full = quad(Vec3(1, -0.5, -1), Vec3(1, -0.5, 1), Vec3(1, 0.5, 1), Vec3(1, 0.5, -1));  // normal -x
  Polygon upper = quad(Vec3(1, -0.5, 0), Vec3(1, -0.5, 1), Vec3(1, 0.5, 1), Vec3(1, 0.5, 0));
  ASSERT_LT(full.normal().x, 0);
  EXPECT_NEAR(formFactorPointPolygon(x, n, full), formFactorPointPolygon(x, n, upper), 1e-15);
  EXPECT_GT(formFactorPointPolygon(x, n, upper), 0.0);
}

// ReceiverFormFactors' lower rules (the closure correction's tiers): at each tier's nearest
// ratio, over random pairs (receiver quads and triangles, sources 0.2-20 receiver radii across
// at any orientation facing it), the relative error of the form factor against an order-8 rule
// stays below 1e-3, and below the base rule's own error at the near rule's ratio (2.2e-3 here),
// which the solver accepts already. Each lower tier nearer than its ratio fails the bound
// (measured: order 2 at 4 radii 4.5e-3, the centroid at 16 radii about 5e-3), and the test
// checks that too, so that it can tell a tier set too low.
TEST(FormFactor, ReceiverTiersAreAccurateFromTheirRatio) {
  using RFF = ReceiverFormFactors;
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> U(0, 1);
  struct Case { RFF::Tier tier; double ratio; double worst = 0; };
  Case cases[] = {{RFF::Tier::Base, RFF::kNearRatio}, {RFF::Tier::Mid, RFF::kMidRatio}, {RFF::Tier::Far, RFF::kFarRatio},
                  {RFF::Tier::Mid, RFF::kMidRatio / 2}, {RFF::Tier::Far, RFF::kFarRatio / 4}};
  for (int t = 0; t < 1500; ++t) {
    Polygon r;
    const double ax = 0.5 + U(rng), ay = 0.5 + U(rng);
    if (t % 2) r = quad(Vec3(0, 0, 0), Vec3(ax, 0, 0), Vec3(ax, ay, 0), Vec3(0, ay, 0));
    else {
      r.n = 3;
      r.v = {Vec3(0, 0, 0), Vec3(ax, 0, 0), Vec3(U(rng) * ax, ay, 0), Vec3(0.0)};
    }
    const RFF ff(r, 3);
    const Vec3 c = r.centroid();
    double rad = 0;
    for (int i = 0; i < r.n; ++i) rad = std::max(rad, glm::length(r.v[size_t(i)] - c));
    const double size = rad * (0.2 + 20 * U(rng) * U(rng));
    const double th = std::acos(0.05 + 0.95 * U(rng)), ph = 2 * M_PI * U(rng);
    const Vec3 dir(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    const Vec3 n = glm::normalize(-dir + 0.8 * Vec3(U(rng) - 0.5, U(rng) - 0.5, U(rng) - 0.5));
    const Vec3 a = glm::normalize(glm::cross(n, std::abs(n.x) < 0.9 ? Vec3(1, 0, 0) : Vec3(0, 1, 0))), b = glm::cross(n, a);
    for (Case& k : cases) {
      // The source square with its nearest point about k.ratio radii from the centroid.
      Polygon s = quad(Vec3(0.0), size * a, size * (a + b), size * b);
      Vec3 off = c + dir * (k.ratio * rad + 0.75 * size) - 0.5 * size * (a + b);
      for (int i = 0; i < 4; ++i) s.v[size_t(i)] += off;
      if (glm::dot(c - s.v[0], s.normal()) <= 0) std::swap(s.v[1], s.v[3]);
      // Scale the offset so that the ratio the receiver measures is the tier's own.
      const double q = ff.ratio(s);
      if (!(q > 0)) continue;
      const double grow = (k.ratio - q) * rad;
      for (int i = 0; i < 4; ++i) s.v[size_t(i)] += grow * dir;
      const double ratio = ff.ratio(s);
      if (std::abs(ratio / k.ratio - 1) > 0.05) continue;  // (the nearest point moved sideways)
      const double ref = formFactorPolygonPolygon(r, s, 8);
      if (!(ref > 1e-12)) continue;
      k.worst = std::max(k.worst, std::abs(ff.to(s, std::max(ratio, RFF::kNearRatio), k.tier) / ref - 1));
    }
  }
  for (int i = 1; i < 3; ++i) {
    EXPECT_LT(cases[i].worst, 1e-3) << "tier " << i << " at " << cases[i].ratio << " radii";
    EXPECT_LT(cases[i].worst, cases[0].worst) << "tier " << i;
  }
  for (int i = 3; i < 5; ++i) EXPECT_GT(cases[i].worst, 1e-3) << "tier " << int(cases[i].tier) << " at " << cases[i].ratio;
  if (getenv("RG_VERBOSE"))
    for (const Case& k : cases) printf("tier %d at %g radii: worst %.2e\n", int(k.tier), k.ratio, k.worst);
}
