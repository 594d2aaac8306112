// Tests of Core/Sampling: every assertion is a number with a tolerance justified either by an
// exact analytic value (rounding-level tolerance) or by the estimator's standard error.
//
// Distribution tests are Pearson chi-square tests in the manner of pbrt-v4's chi2 test: bin the
// samples, compare with the expected counts, pool bins with expected count < 5, and reject at
// significance kAlpha = 1e-3 after a Sidak correction over the kNumChi2Tests chi-square tests in
// this file (per-test level 1 - (1 - kAlpha)^(1/kNumChi2Tests) ~ 8e-5). The bins are chosen so
// that the expected counts are EXACT rather than numerically integrated: sub-triangles or
// sub-rectangles of the polygon (whose solid angles, or projected solid angles, are closed form),
// or (cos theta, phi) cells, over which a cos(theta) pdf integrates in closed form.
// All random streams are fixed, so the tests are deterministic; the statistical tolerances say
// how unlikely a failure of a correct implementation would be for a random seed.
#include "Error.h"
#include "sampling/Sampling.h"
#include "ChiSquare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

using namespace rg;
namespace chi2 = rgtest::chi2;

namespace {

constexpr double kAlpha = 1e-3;
constexpr int kNumChi2Tests = 13;  // keep equal to the number of expectChi2() calls below

const double kChi2Level = chi2::sidakLevel(kAlpha, kNumChi2Tests);

void expectChi2(const std::vector<double>& obs, const std::vector<double>& expd, const char* what) {
  chi2::expectChi2(obs, expd, what, kChi2Level);
}

// ----------------------------------------------------------------------------- statistics ----

struct MeanSe {
  double mean = 0, se = 0;
};
/// Running mean and standard error of the mean (Welford).
struct Accum {
  long n = 0;
  double mean = 0, m2 = 0;
  void add(double v) {
    ++n;
    double d = v - mean;
    mean += d / n;
    m2 += d * (v - mean);
  }
  MeanSe get() const { return {mean, n > 1 ? std::sqrt(m2 / (n - 1) / n) : 0.0}; }
};

// ------------------------------------------------------------------------------- geometry ----

Polygon tri(const Vec3& a, const Vec3& b, const Vec3& c) {
  Polygon p;
  p.n = 3;
  p.v = {a, b, c, Vec3(0.0)};
  return p;
}
Polygon quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Polygon p;
  p.n = 4;
  p.v = {a, b, c, d};
  return p;
}
/// Reverse the vertex order if needed so that x is on the polygon's normal side.
Polygon facing(Polygon p, const Vec3& x) {
  if (glm::dot(x - p.centroid(), p.normal()) < 0) std::reverse(p.v.begin(), p.v.begin() + p.n);
  return p;
}
/// Convex quad in the plane through o spanned by e1, e2, from 2D coordinates (planar by
/// construction).
Polygon planarQuad(const Vec3& o, const Vec3& e1, const Vec3& e2, const double (&uv)[4][2]) {
  return quad(o + uv[0][0] * e1 + uv[0][1] * e2, o + uv[1][0] * e1 + uv[1][1] * e2, o + uv[2][0] * e1 + uv[2][1] * e2,
              o + uv[3][0] * e1 + uv[3][1] * e2);
}
/// The quad used for "pole inside, one corner below the horizon" (x = 0, n ~ (0.2, 0.1, 1)):
/// corners (-1,-1,1.3), (1.5,-0.8,-0.41), (1.3,1.2,0.13), (-0.9,1,1.63); the ray along n meets it
/// at plane coordinates (0.14, 0.07), well inside.
Polygon poleQuad() {
  return planarQuad(Vec3(0, 0, 0.8), Vec3(1, 0, -0.7), Vec3(0, 1, 0.2), {{-1, -1}, {1.5, -0.8}, {1.3, 1.2}, {-0.9, 1.0}});
}
Polygon translated(Polygon p, const Vec3& o) {
  for (int i = 0; i < p.n; ++i) p.v[i] += o;
  return p;
}

/// Independent ray/convex polygon test (plane intersection, then edge half-planes): used to
/// check the samplers without relying on their own hit tests.
bool rayHitsPolygon(const Vec3& x, const Vec3& d, const Polygon& p) {
  Vec3 pn = p.normal();
  double den = glm::dot(d, pn);
  if (den == 0) return false;
  double t = glm::dot(p.v[0] - x, pn) / den;
  if (!(t > 0)) return false;
  Vec3 q = x + t * d;
  double scale = 0;
  for (int i = 0; i < p.n; ++i) scale = std::max(scale, glm::length(p.v[(i + 1) % p.n] - p.v[i]));
  for (int i = 0; i < p.n; ++i) {
    Vec3 e = p.v[(i + 1) % p.n] - p.v[i];
    if (glm::dot(glm::cross(e, q - p.v[i]), pn) < -1e-12 * scale * scale) return false;
  }
  return true;
}

/// Barycentric coordinates (l1 towards b, l2 towards c) of the point where the ray from x along
/// d meets the plane of abc, from triple products (ratios of the volumes of the cone on x).
/// False if the ray is parallel to the plane or points away from it.
bool baryFromDir(const Vec3& x, const Vec3& d, const Vec3& a, const Vec3& b, const Vec3& c, double& l1,
                 double& l2) {
  Vec3 ra = a - x, rb = b - x, rc = c - x;
  double wa = glm::dot(d, glm::cross(rb, c - b));
  double wb = glm::dot(d, glm::cross(rc, a - c));
  double wc = glm::dot(d, glm::cross(ra, b - a));
  double sum = wa + wb + wc;
  double det = glm::dot(ra, glm::cross(b - a, c - a));
  if (sum == 0 || sum * det <= 0) return false;
  l1 = wb / sum;
  l2 = wc / sum;
  return true;
}

/// Cells of a triangle: a K x K barycentric grid gives K^2 sub-triangles (upright and inverted).
/// Cell ids are 2*(i*K + j) + inverted, in an array of 2K^2 (unused ids have no area).
struct TriGrid {
  Vec3 a, b, c;
  int K;
  Vec3 P(int i, int j) const { return a + (double(i) / K) * (b - a) + (double(j) / K) * (c - a); }
  int cells() const { return 2 * K * K; }
  bool cellTriangle(int id, Vec3& p0, Vec3& p1, Vec3& p2) const {
    int inv = id % 2, ij = id / 2, i = ij / K, j = ij % K;
    if (!inv && i + j <= K - 1) {
      p0 = P(i, j); p1 = P(i + 1, j); p2 = P(i, j + 1);
      return true;
    }
    if (inv && i + j <= K - 2) {
      p0 = P(i + 1, j); p1 = P(i + 1, j + 1); p2 = P(i, j + 1);
      return true;
    }
    return false;
  }
  /// Cell of barycentric (l1, l2); -1 if outside beyond tol.
  int cellOf(double l1, double l2, double tol = 1e-9) const {
    if (l1 < -tol || l2 < -tol || l1 + l2 > 1 + tol) return -1;
    l1 = std::max(l1, 0.0);
    l2 = std::max(l2, 0.0);
    double s = l1 * K, t = l2 * K;
    int i = std::min(static_cast<int>(s), K - 1), j = std::min(static_cast<int>(t), K - 1);
    if (i + j > K - 1) j = K - 1 - i;
    bool inv = (s - i) + (t - j) > 1 && i + j <= K - 2;
    return 2 * (i * K + j) + (inv ? 1 : 0);
  }
};

/// Gauss-Legendre nodes and weights on [0,1] (Newton on P_n).
void gaussLegendre01(int n, std::vector<double>& xs, std::vector<double>& ws) {
  xs.resize(n);
  ws.resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), pp = 0;
    for (int it = 0; it < 100; ++it) {
      double p1 = 1, p2 = 0;
      for (int k = 1; k <= n; ++k) {
        double p3 = p2;
        p2 = p1;
        p1 = ((2 * k - 1) * z * p2 - (k - 1) * p3) / k;
      }
      pp = n * (z * p1 - p2) / (z * z - 1);
      double dz = p1 / pp;
      z -= dz;
      if (std::fabs(dz) < 1e-16) break;
    }
    xs[i] = 0.5 * (1 - z);
    ws[i] = 1.0 / ((1 - z * z) * pp * pp);  // = w_i / 2 for [-1,1] -> [0,1]
  }
}

/// Point-to-polygon form factor by Gauss quadrature of cos(theta_x) cos(theta_y) / (pi r^2) over
/// a triangle (Duffy's collapsed square, split into 4^levels sub-triangles). The integrand must
/// be smooth on the triangle (no horizon crossing inside it): an independent reference for
/// Lambert's formula, accurate to ~1e-13 for the configurations used.
double quadratureFormFactorTri(const Vec3& x, const Vec3& n, const Vec3& a, const Vec3& b, const Vec3& c,
                               int levels = 3, int order = 16) {
  std::vector<double> gx, gw;
  gaussLegendre01(order, gx, gw);
  Vec3 pn = glm::normalize(glm::cross(b - a, c - a));
  if (glm::dot(x - a, pn) < 0) pn = -pn;
  std::vector<std::array<Vec3, 3>> tris{{a, b, c}};
  for (int l = 0; l < levels; ++l) {
    std::vector<std::array<Vec3, 3>> next;
    for (auto& t : tris) {
      Vec3 ab = 0.5 * (t[0] + t[1]), bc = 0.5 * (t[1] + t[2]), ca = 0.5 * (t[2] + t[0]);
      next.push_back({t[0], ab, ca});
      next.push_back({ab, t[1], bc});
      next.push_back({ca, bc, t[2]});
      next.push_back({ab, bc, ca});
    }
    tris.swap(next);
  }
  double sum = 0;
  for (auto& t : tris) {
    double area2 = glm::length(glm::cross(t[1] - t[0], t[2] - t[0]));  // 2 * area
    for (int i = 0; i < order; ++i)
      for (int k = 0; k < order; ++k) {
        // Duffy: (s, r) in [0,1]^2 -> barycentric (s (1 - r), s r), Jacobian s.
        double s = gx[i], r = gx[k];
        Vec3 y = t[0] + s * (1 - r) * (t[1] - t[0]) + s * r * (t[2] - t[0]);
        Vec3 w = y - x;
        double r2 = glm::dot(w, w), rl = std::sqrt(r2);
        double cx = glm::dot(n, w) / rl, cy = glm::dot(pn, -w) / rl;
        sum += gw[i] * gw[k] * s * area2 * cx * cy / (kPi * r2);
      }
  }
  return sum;
}

/// Clip a polygon (as a vertex list) to the half-space (y - x).n >= 0 and fan-triangulate it
/// (test-local, for the quadrature reference).
std::vector<std::array<Vec3, 3>> clipAndFan(const Vec3& x, const Vec3& n, const std::vector<Vec3>& poly) {
  std::vector<Vec3> out;
  for (size_t k = 0; k < poly.size(); ++k) {
    Vec3 P = poly[k], Q = poly[(k + 1) % poly.size()];
    double hp = glm::dot(P - x, n), hq = glm::dot(Q - x, n);
    if (hp >= 0) out.push_back(P);
    if ((hp > 0 && hq < 0) || (hp < 0 && hq > 0)) out.push_back(P + (hp / (hp - hq)) * (Q - P));
  }
  std::vector<std::array<Vec3, 3>> fan;
  for (size_t k = 1; k + 1 < out.size(); ++k) fan.push_back({out[0], out[k], out[k + 1]});
  return fan;
}

double quadratureFormFactor(const Vec3& x, const Vec3& n, const Polygon& p) {
  std::vector<Vec3> v(p.v.begin(), p.v.begin() + p.n);
  double f = 0;
  for (auto& t : clipAndFan(x, n, v)) f += quadratureFormFactorTri(x, n, t[0], t[1], t[2]);
  return f;
}

/// Form factor from a point to a parallel rectangle [0,X] x [0,Y] at height 1 above a corner
/// (classical closed form, e.g. Howell's catalogue, configuration B-3).
double ffParallelCorner(double X, double Y) {
  double a = std::sqrt(1 + X * X), b = std::sqrt(1 + Y * Y);
  return (X / a * std::atan(Y / a) + Y / b * std::atan(X / b)) / (2 * kPi);
}

/// Solid angle of a planar convex polygon seen from height h above an interior point f of it:
/// 2pi minus the solid angle of the rest of the plane, int_outside h (r^2+h^2)^-3/2 dA =
/// sum over directions phi of h / sqrt(rho(phi)^2 + h^2) = h oint dphi / rho(phi) + O(h^3/rho^3).
/// For an edge at distance p from f, int cos(psi)/p dpsi = (t_b/|b-f| - t_a/|a-f|)/p, with t the
/// abscissa along the edge from the foot of the perpendicular.
double nearFieldSolidAngle(const Polygon& poly, const Vec3& f, double h) {
  double sum = 0;
  for (int i = 0; i < poly.n; ++i) {
    Vec3 a = poly.v[i], b = poly.v[(i + 1) % poly.n], e = glm::normalize(b - a);
    Vec3 q = a + glm::dot(f - a, e) * e;
    double p = glm::length(f - q), ta = glm::dot(a - q, e), tb = glm::dot(b - q, e);
    sum += (tb / glm::length(b - f) - ta / glm::length(a - f)) / p;
  }
  return 2 * kPi - h * sum;
}

/// Uniform direction in the cone of half-angle acos(cosMax) around unit axis w.
Vec3 uniformInCone(const Vec3& w, double cosMax, double u1, double u2) {
  Vec3 t, b;
  makeFrame(w, t, b);
  double z = 1 - u1 * (1 - cosMax), s = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * kPi * u2;
  return s * std::cos(phi) * t + s * std::sin(phi) * b + z * w;
}

/// Smallest cone around the centroid direction containing the polygon's vertex directions (it
/// contains the whole spherical polygon, which is convex), slightly enlarged.
double enclosingConeCos(const Vec3& x, const Polygon& p, Vec3& axis) {
  axis = glm::normalize(p.centroid() - x);
  double cmin = 1;
  for (int i = 0; i < p.n; ++i) cmin = std::min(cmin, glm::dot(axis, glm::normalize(p.v[i] - x)));
  return std::cos(std::acos(cmin) * 1.01 + 1e-6);
}

bool isUnitFinite(const Vec3& d) {
  return std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.z) && std::fabs(glm::length(d) - 1) < 1e-12;
}

/// "The pdf 1/Omega integrates to 1" is "Omega is the measure of the polygon's region": estimate
/// that measure with directions uniform in an enclosing cone of measure M = 2pi(1 - cosMax),
/// hits counted by the independent ray test; the hit fraction f has binomial standard error
/// sqrt(f(1-f)/N); assert Omega/M within 4 of them.
void expectSolidAngleIsMeasure(const Vec3& x, const Polygon& p, double omega, uint64_t seed, const char* what) {
  Vec3 axis;
  double cmax = enclosingConeCos(x, p, axis), M = 2 * kPi * (1 - cmax);
  Rng rng(seed, 4);
  const int N = 400000;
  int hits = 0;
  for (int i = 0; i < N; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    hits += rayHitsPolygon(x, uniformInCone(axis, cmax, u1, u2), p);
  }
  double f = double(hits) / N, fExp = omega / M;
  EXPECT_GT(fExp, 0.2) << what;  // a reasonably tight cone, so the test has power
  EXPECT_NEAR(f, fExp, 4 * std::sqrt(fExp * (1 - fExp) / N)) << what;
}

} // namespace

// =============================================================================================
// Rng
// =============================================================================================

TEST(SamplingRng, MatchesPcg32Reference) {
  // pcg32_srandom_r(&rng, 42, 54) in O'Neill's reference pcg32-demo: first six outputs.
  Rng rng(42, 54);
  const uint32_t expected[] = {0xa15c02b7u, 0x7b47f409u, 0xba1d3330u, 0x83d2f293u, 0xbfa4784bu, 0xcbed606eu};
  for (uint32_t e : expected) EXPECT_EQ(rng.next(), e);
}

TEST(SamplingRng, UniformIsInUnitIntervalWithCorrectMoments) {
  // N = 1e6 uniforms: the mean has standard error sqrt(1/12/N) = 2.9e-4 and the mean of u^2
  // (1/3) has sqrt((1/5 - 1/9)/N) = 3.0e-4; assert both within 4 standard errors.
  Rng rng(7, 3);
  const int N = 1000000;
  double s = 0, s2 = 0, mn = 1, mx = 0;
  for (int i = 0; i < N; ++i) {
    double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    s += u;
    s2 += u * u;
    mn = std::min(mn, u);
    mx = std::max(mx, u);
  }
  EXPECT_NEAR(s / N, 0.5, 4 * std::sqrt(1.0 / 12 / N));
  EXPECT_NEAR(s2 / N, 1.0 / 3, 4 * std::sqrt((1.0 / 5 - 1.0 / 9) / N));
  EXPECT_LT(mn, 1e-5);  // P(min > 1e-5) = (1 - 1e-5)^1e6 = e^-10
  EXPECT_GT(mx, 1 - 1e-5);
}

TEST(SamplingRng, AdvanceStreamsAndHash) {
  Rng a(123, 9), b(123, 9);
  for (int i = 0; i < 1000; ++i) a.next();
  b.advance(1000);
  EXPECT_EQ(a.next(), b.next());
  b.advance(-1001);  // back to the start
  Rng c(123, 9);
  EXPECT_EQ(b.next(), c.next());
  // Different streams of the same seed give different sequences (equal first outputs of 4 in a
  // row would have probability 2^-128).
  Rng s1(5, 1), s2(5, 2);
  int same = 0;
  for (int i = 0; i < 4; ++i) same += s1.next() == s2.next();
  EXPECT_LT(same, 4);
  EXPECT_EQ(hashCombine(1, 2), hashCombine(1, 2));
  EXPECT_NE(hashCombine(1, 2), hashCombine(2, 1));
  EXPECT_NE(hashCombine(0, 0), hashCombine(0, 1));
  EXPECT_NE(hashCombine(0, 0), 0u);
}

// =============================================================================================
// Cosine-weighted hemisphere
// =============================================================================================

TEST(CosineHemisphere, PdfIntegratesToOne) {
  // Integral over the hemisphere of cos/pi: in (z, phi), dw = dz dphi, so 2pi * int_0^1 z/pi dz.
  // A 16-point Gauss-Legendre rule is exact for this polynomial: tolerance is rounding, 1e-14.
  std::vector<double> x, w;
  gaussLegendre01(16, x, w);
  double I = 0;
  for (int i = 0; i < 16; ++i) I += w[i] * 2 * kPi * cosineHemispherePdf(x[i]);
  EXPECT_NEAR(I, 1.0, 1e-14);
  EXPECT_EQ(cosineHemispherePdf(-0.5), 0.0);
}

TEST(CosineHemisphere, Chi2) {
  // Bins: 10 in z = cos(theta) x 20 in phi. With pdf cos/pi, P(z in [za,zb], phi in [pa,pb]) =
  // (pb - pa)/(2pi) * (zb^2 - za^2), exactly.
  const int NZ = 10, NP = 20, N = 200000;
  const chi2::ZPhiBins bins{NZ, NP};
  std::vector<double> obs(bins.cells(), 0), expd(bins.cells());
  for (int i = 0; i < NZ; ++i)
    for (int k = 0; k < NP; ++k)
      expd[i * NP + k] = N * (1.0 / NP) * (std::pow((i + 1.0) / NZ, 2) - std::pow(double(i) / NZ, 2));
  Rng rng(11, 1);
  for (int s = 0; s < N; ++s) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 d = sampleCosineHemisphere(u1, u2);
    ASSERT_TRUE(isUnitFinite(d));
    ASSERT_GE(d.z, 0.0);
    obs[bins.cellOf(d.z, chi2::ZPhiBins::azimuth(d.x, d.y))] += 1;
  }
  expectChi2(obs, expd, "cosine hemisphere");
}

// =============================================================================================
// Spherical triangles (Arvo)
// =============================================================================================

TEST(SphericalTriangle, OctantSolidAngleAndSamplesInside) {
  // The octant triangle seen from the origin covers 1/8 of the sphere: pi/2 exactly (rounding).
  Vec3 o(0.0), a(1, 0, 0), b(0, 1, 0), c(0, 0, 1);
  SphericalTriangle T(o, a, b, c);
  ASSERT_TRUE(T.valid());
  EXPECT_NEAR(T.solidAngle(), kPi / 2, 4e-16);
  EXPECT_NEAR(triangleSolidAngle(o, c, b, a), kPi / 2, 4e-16);  // orientation does not matter
  // Every sample lies in the octant: all three components >= 0 (up to rounding, 1e-15).
  Rng rng(1, 2);
  for (int i = 0; i < 100000; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 d = T.sample(u1, u2);
    ASSERT_TRUE(isUnitFinite(d));
    ASSERT_GE(d.x, -1e-15);
    ASSERT_GE(d.y, -1e-15);
    ASSERT_GE(d.z, -1e-15);
  }
  // Edges of the parametrization: u2 = 0 -> B; u1 = 0 -> arc BA (z = 0); u1 = 1 -> arc BC
  // (x = 0); u -> (1,1) -> C.
  EXPECT_NEAR(glm::length(T.sample(0.5, 0) - b), 0, 1e-15);
  EXPECT_NEAR(T.sample(0, 0.5).z, 0, 1e-15);
  EXPECT_NEAR(T.sample(1, 0.5).x, 0, 1e-15);
  EXPECT_NEAR(glm::length(T.sample(1, 1) - c), 0, 1e-14);
}

TEST(SphericalTriangle, SolidAngleIsMeasureOfRegion) {
  Vec3 x(0.1, -0.2, 0.05);
  Polygon p = facing(tri(Vec3(1, 0.2, 0.3), Vec3(-0.3, 1.1, 0.4), Vec3(0.2, 0.1, 1.3)), x);
  SphericalTriangle T(x, p.v[0], p.v[1], p.v[2]);
  expectSolidAngleIsMeasure(x, p, T.solidAngle(), 3, "spherical triangle");
}

namespace {
/// Chi-square test of a triangle sampler on K x K barycentric cells. The expected probability of
/// a cell is its solid angle over the whole (Van Oosterom-Strackee, exact up to rounding; the
/// cells' sum is checked against the total to addTol, which must cover the rounding of the cell
/// vertices: eps * |coordinates| / cell size). All samples must fall inside the triangle.
template <class Sampler>
void triangleCellChi2(const Sampler& S, const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c, int K,
                      int N, uint64_t seed, const char* what, double addTol = 1e-12) {
  TriGrid g{a, b, c, K};
  std::vector<double> obs(g.cells(), 0), expd(g.cells(), 0);
  double total = triangleSolidAngle(x, a, b, c), sum = 0;
  for (int id = 0; id < g.cells(); ++id) {
    Vec3 p0, p1, p2;
    if (g.cellTriangle(id, p0, p1, p2)) {
      expd[id] = triangleSolidAngle(x, p0, p1, p2);
      sum += expd[id];
    }
  }
  EXPECT_NEAR(sum / total, 1.0, addTol) << what;  // additivity of the cell solid angles
  for (double& e : expd) e *= N / sum;
  Rng rng(seed, 77);
  int outside = 0;
  for (int s = 0; s < N; ++s) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 d = S.sample(u1, u2);
    ASSERT_TRUE(isUnitFinite(d)) << what;
    double l1, l2;
    int id = baryFromDir(x, d, a, b, c, l1, l2) ? g.cellOf(l1, l2) : -1;
    if (id < 0) {
      ++outside;
      continue;
    }
    obs[id] += 1;
  }
  EXPECT_EQ(outside, 0) << what;
  expectChi2(obs, expd, what);
}
} // namespace

TEST(SphericalTriangle, Chi2) {
  // A generic, fairly large triangle (Omega = 0.78 sr), 8x8 cells, 2e5 samples.
  Vec3 x(0.1, -0.2, 0.05), a(1, 0.2, 0.3), b(-0.3, 1.1, 0.4), c(0.2, 0.1, 1.3);
  SphericalTriangle T(x, a, b, c);
  ASSERT_TRUE(T.valid());
  EXPECT_NEAR(T.pdf() * T.solidAngle(), 1.0, 1e-15);
  triangleCellChi2(T, x, a, b, c, 8, 200000, 5, "spherical triangle");
}

TEST(SphericalTriangle, Chi2TinyAndFar) {
  // A triangle 1e-7 across at distance ~1.7, Omega ~ 1e-15 sr: with Arvo's
  // original formulas (q = cos b, sqrt(1 - q^2), 1 - C'.B) the parametrization would be lost to
  // cancellation; the rewritten one keeps the distribution at this size.
  Vec3 x(0.3, -0.2, 0.1), base(1.0, 0.7, 1.2);
  Vec3 a = base, b = base + Vec3(1e-7, 0.2e-7, -0.1e-7), c = base + Vec3(0.3e-7, 0.4e-7, 0.25e-7);
  SphericalTriangle T(x, a, b, c);
  ASSERT_TRUE(T.valid());
  EXPECT_GT(T.solidAngle(), 1e-16);
  EXPECT_LT(T.solidAngle(), 1e-14);
  // Cell vertices ~2 in magnitude, cells 1.7e-8 wide: rounding 2.2e-16 * 2 / 1.7e-8 = 2.6e-8
  // relative on each cell's edges; the additivity check gets 1e-7.
  triangleCellChi2(T, x, a, b, c, 6, 100000, 6, "tiny spherical triangle", 1e-7);
  // Even smaller (1e-9 across, Omega ~ 1e-19 sr, just above kMinSolidAngle): still valid and
  // every sample lands on the triangle.
  Vec3 b2 = a + 1e-2 * (b - a), c2 = a + 1e-2 * (c - a);
  SphericalTriangle T2(x, a, b2, c2);
  ASSERT_TRUE(T2.valid());
  Rng rng(9, 9);
  for (int i = 0; i < 10000; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform(), l1, l2;
    Vec3 d = T2.sample(u1, u2);
    ASSERT_TRUE(baryFromDir(x, d, a, b2, c2, l1, l2));
    // The direction itself is only known to ~1e-16 rad, i.e. ~1e-7 of this triangle's width.
    ASSERT_GE(l1, -1e-6);
    ASSERT_GE(l2, -1e-6);
    ASSERT_LE(l1 + l2, 1 + 1e-6);
  }
}

TEST(SphericalTriangle, DegenerateInputsGiveNoNaN) {
  Vec3 x(0.0), a(1, 0, 1), b(0, 1, 1), c(-1, -1, 1);
  struct Case {
    Vec3 x, a, b, c;
  } cases[] = {
      {x, a, b, a + 2.0 * (b - a)},        // collinear vertices
      {x, a, a, c},                        // repeated vertex
      {x, a, a, a},                        // a point
      {Vec3(0, 0, 1), a, b, c},            // x inside the triangle, in its plane
      {Vec3(5, 5, 1), a, b, c},            // x in the plane, outside
      {a, a, b, c},                        // x at a vertex
      {x, a, b, a + (b - a) * 1e-30 + Vec3(0, 0, 1e-30)},  // vanishing area
  };
  for (const Case& k : cases) {
    double om = triangleSolidAngle(k.x, k.a, k.b, k.c);
    EXPECT_TRUE(std::isfinite(om));
    EXPECT_GE(om, 0.0);
    EXPECT_LT(om, 1e-20);
    SphericalTriangle T(k.x, k.a, k.b, k.c);
    EXPECT_FALSE(T.valid());
    EXPECT_EQ(T.pdf(), 0.0);
    for (double u : {0.0, 0.3, 0.999999}) EXPECT_TRUE(isUnitFinite(T.sample(u, 1 - u)));
  }
}

// =============================================================================================
// Spherical rectangles (Urena et al.)
// =============================================================================================

namespace {
/// Solid angle of an axis-aligned rectangle [xa,xb] x [ya,yb] in the plane at distance h from
/// the point, by inclusion-exclusion of F(X,Y) = atan(XY / (h sqrt(X^2 + Y^2 + h^2))), the signed
/// solid angle of [0,X] x [0,Y] (an independent closed form).
double rectSolidAngleClosedForm(double xa, double xb, double ya, double yb, double h) {
  auto F = [h](double X, double Y) { return std::atan(X * Y / (h * std::sqrt(X * X + Y * Y + h * h))); };
  return F(xb, yb) - F(xb, ya) - F(xa, yb) + F(xa, ya);
}

/// Chi-square test of a rectangle sampler on K x K sub-rectangles (expected: sub-rectangle solid
/// angles, two Van Oosterom-Strackee triangles each, exact up to rounding).
template <class Sampler>
void rectCellChi2(const Sampler& S, const Vec3& x, const Vec3& corner, const Vec3& e0, const Vec3& e1, int K, int N,
                  uint64_t seed, const char* what) {
  std::vector<double> obs(K * K, 0), expd(K * K, 0);
  double sum = 0;
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) {
      Vec3 p00 = corner + (double(i) / K) * e0 + (double(j) / K) * e1;
      Vec3 p10 = p00 + e0 / double(K), p01 = p00 + e1 / double(K), p11 = p10 + e1 / double(K);
      expd[i * K + j] = triangleSolidAngle(x, p00, p10, p11) + triangleSolidAngle(x, p00, p11, p01);
      sum += expd[i * K + j];
    }
  for (double& e : expd) e *= N / sum;
  Rng rng(seed, 5);
  int outside = 0;
  for (int s = 0; s < N; ++s) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 d = S.sample(u1, u2);
    ASSERT_TRUE(isUnitFinite(d)) << what;
    double l1, l2;
    if (!baryFromDir(x, d, corner, corner + e0, corner + e1, l1, l2) || l1 < -1e-9 || l2 < -1e-9 ||
        l1 > 1 + 1e-9 || l2 > 1 + 1e-9) {
      ++outside;
      continue;
    }
    int i = std::min(std::max(static_cast<int>(l1 * K), 0), K - 1), j = std::min(std::max(static_cast<int>(l2 * K), 0), K - 1);
    obs[i * K + j] += 1;
  }
  EXPECT_EQ(outside, 0) << what;
  expectChi2(obs, expd, what);
}
} // namespace

TEST(SphericalRectangle, SolidAngleMatchesClosedFormAndIsRectangle) {
  // Rectangle [x0,x1] x [y0,y1] at distance h in a rotated frame: compare with inclusion-
  // exclusion of the corner formula (both exact: tolerance 1e-13 relative covers rounding of
  // the O(1) terms of the inclusion-exclusion).
  Vec3 X = glm::normalize(Vec3(1, 0.2, -0.3)), Z = glm::normalize(glm::cross(X, Vec3(0.1, 1, 0.2))),
       Y = glm::cross(Z, X);
  Vec3 x(0.3, -0.4, 0.2);
  double x0 = -0.4, x1 = 1.3, y0 = 0.2, y1 = 0.9, h = 0.7;
  Vec3 corner = x + x0 * X + y0 * Y - h * Z;
  SphericalRectangle R(x, corner, (x1 - x0) * X, (y1 - y0) * Y);
  ASSERT_TRUE(R.valid());
  double ref = rectSolidAngleClosedForm(x0, x1, y0, y1, h);
  EXPECT_NEAR(R.solidAngle() / ref, 1.0, 1e-13);
  // The same from the other side of the plane.
  SphericalRectangle R2(x - 2 * h * Z, corner, (x1 - x0) * X, (y1 - y0) * Y);
  EXPECT_NEAR(R2.solidAngle() / ref, 1.0, 1e-13);

  Polygon q = quad(corner, corner + (x1 - x0) * X, corner + (x1 - x0) * X + (y1 - y0) * Y, corner + (y1 - y0) * Y);
  EXPECT_TRUE(SphericalRectangle::isRectangle(q));
  Polygon skew = q;
  skew.v[2] += 1e-6 * X;  // a trapezoid
  EXPECT_FALSE(SphericalRectangle::isRectangle(skew));
  EXPECT_TRUE(SphericalRectangle::isRectangle(skew, 1e-5));
  Polygon rhombus = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1.5, 1, 0), Vec3(0.5, 1, 0));  // parallelogram
  EXPECT_FALSE(SphericalRectangle::isRectangle(rhombus));
  EXPECT_FALSE(SphericalRectangle::isRectangle(tri(Vec3(0.0), Vec3(1, 0, 0), Vec3(0, 1, 0))));
}

TEST(SphericalRectangle, SolidAngleIsMeasureOfRegion) {
  Vec3 x(0.2, 0.1, 0.0);
  Vec3 corner(-0.6, -0.3, 0.8), e0(1.1, 0, 0.3), e1(0, 0.9, 0);
  Polygon p = facing(quad(corner, corner + e0, corner + e0 + e1, corner + e1), x);
  SphericalRectangle R(x, corner, e0, e1);
  expectSolidAngleIsMeasure(x, p, R.solidAngle(), 4, "spherical rectangle");
}

TEST(SphericalRectangle, Chi2) {
  // Oblique rectangle with x's foot outside it in both directions (so |G(x0)|, sin(gamma) and
  // r0 != r1 all matter); 8x8 cells, 2e5 samples.
  Vec3 x(-0.9, -1.0, 0.1), corner(-0.6, -0.3, 0.8), e0(1.1, 0, 0.3), e1(0, 0.9, 0);
  SphericalRectangle R(x, corner, e0, e1);
  ASSERT_TRUE(R.valid());
  rectCellChi2(R, x, corner, e0, e1, 8, 200000, 8, "spherical rectangle, foot outside");
}

TEST(SphericalRectangle, Chi2FootInside) {
  // x's foot inside the rectangle (the corner closed form gives Omega), off-centre; 8x8 cells.
  Vec3 x(0.2, 0.1, 0.0), corner(-0.6, -0.3, 0.8), e0(1.1, 0, 0.3), e1(0, 0.9, 0);
  SphericalRectangle R(x, corner, e0, e1);
  ASSERT_TRUE(R.valid());
  rectCellChi2(R, x, corner, e0, e1, 8, 200000, 10, "spherical rectangle, foot inside");
}

TEST(SphericalRectangle, Chi2SmallFarOffAxis) {
  // At SolidAngleSampler's switch-over size: Omega ~ 1e-6 sr, far off-axis (the worst case of
  // the closed form, whose error grows like eps * |G(x0)| / Omega).
  // A strip 2e-6 wide and 1 long at abscissa 1, height 0.5, y in [-0.3, 0.7]: G(x0) ~ 0.9
  // while Omega ~ 5e-7.
  Vec3 x(0.0), corner(1.0, -0.3, 0.5), e0(2e-6, 0, 0), e1(0, 1, 0);
  SphericalRectangle R(x, corner, e0, e1);
  ASSERT_TRUE(R.valid());
  EXPECT_GT(R.solidAngle(), 1e-7);
  EXPECT_LT(R.solidAngle(), SphericalRectangle::kAccurateSolidAngle);
  rectCellChi2(R, x, corner, e0, e1, 6, 100000, 9, "small far spherical rectangle");
}

TEST(SphericalRectangle, Chi2EdgeOnFarAlongY) {
  // Seen almost edge-on: 2e-8 wide, 1e-8 below x's level, extending from y = 1 to 2 (Omega =
  // 7.5e-17). Here b0 ~ -1, b1 ~ +1, and N = b0 cos(gamma) + b1, the numerator of G(x0) and
  // 1 - hv^2 all cancel to ~1e-16 unless formed as in Sampling.cpp: each naive form alone gives
  // chi2 > 1e5 on 35 dof. 6x6 cells, 1e5 samples.
  Vec3 x(0.0), corner(-1e-8, 1.0, -1e-8), e0(2e-8, 0, 0), e1(0, 1, 0);
  SphericalRectangle R(x, corner, e0, e1);
  ASSERT_TRUE(R.valid());
  EXPECT_LT(R.solidAngle(), 1e-16);
  rectCellChi2(R, x, corner, e0, e1, 6, 100000, 14, "edge-on spherical rectangle");
}

// =============================================================================================
// SolidAngleSampler (method B)
// =============================================================================================

TEST(SolidAngleSampler, NonRectangularQuadChi2) {
  // A convex, planar, non-rectangular quad. Cells: the quad is cut along v1-v3, each half into
  // 6x6 sub-triangles (the check does not depend on the diagonal the sampler splits along).
  Vec3 x(0.1, 0.0, -0.1);
  Polygon p = facing(planarQuad(Vec3(0, 0, 1), Vec3(1, 0, 0.1), Vec3(0, 1, -0.15),
                                {{-0.7, -0.5}, {0.9, -0.4}, {0.6, 0.8}, {-0.4, 0.5}}), x);
  ASSERT_FALSE(SphericalRectangle::isRectangle(p));
  SolidAngleSampler S(x, p);
  ASSERT_TRUE(S.valid());
  EXPECT_FALSE(S.usesRectangle());
  double ref = triangleSolidAngle(x, p.v[1], p.v[2], p.v[3]) + triangleSolidAngle(x, p.v[1], p.v[3], p.v[0]);
  EXPECT_NEAR(S.solidAngle() / ref, 1.0, 1e-13);  // either diagonal gives the same total
  EXPECT_NEAR(S.pdf() * S.solidAngle(), 1.0, 1e-15);
  expectSolidAngleIsMeasure(x, p, S.solidAngle(), 15, "solid angle sampler, quad");

  const int K = 6, N = 200000;
  TriGrid g1{p.v[1], p.v[2], p.v[3], K}, g2{p.v[1], p.v[3], p.v[0], K};
  std::vector<double> obs(2 * g1.cells(), 0), expd(2 * g1.cells(), 0);
  double sum = 0;
  for (int half = 0; half < 2; ++half) {
    const TriGrid& g = half ? g2 : g1;
    for (int id = 0; id < g.cells(); ++id) {
      Vec3 p0, p1, p2;
      if (g.cellTriangle(id, p0, p1, p2)) sum += expd[half * g.cells() + id] = triangleSolidAngle(x, p0, p1, p2);
    }
  }
  EXPECT_NEAR(sum / ref, 1.0, 1e-9);
  for (double& e : expd) e *= N / sum;
  Rng rng(12, 12);
  int outside = 0;
  for (int s = 0; s < N; ++s) {
    double u1 = rng.uniform(), u2 = rng.uniform(), l1, l2;
    Vec3 d = S.sample(u1, u2);
    ASSERT_TRUE(isUnitFinite(d));
    int id = -1;
    if (baryFromDir(x, d, g1.a, g1.b, g1.c, l1, l2) && (id = g1.cellOf(l1, l2, 0.0)) >= 0) {
      obs[id] += 1;
    } else if (baryFromDir(x, d, g2.a, g2.b, g2.c, l1, l2) && (id = g2.cellOf(l1, l2)) >= 0) {
      obs[g1.cells() + id] += 1;
    } else {
      ++outside;
    }
  }
  EXPECT_EQ(outside, 0);
  expectChi2(obs, expd, "solid angle sampler, quad");
}

TEST(SolidAngleSampler, RectangleUsesUrenaAndTinyRectangleFallsBack) {
  Vec3 x(0.2, 0.1, 0.0), corner(-0.6, -0.3, 0.8), e0(1.1, 0, 0.3), e1(0, 0.9, 0);
  Polygon p = facing(quad(corner, corner + e0, corner + e0 + e1, corner + e1), x);
  SolidAngleSampler S(x, p);
  ASSERT_TRUE(S.valid());
  EXPECT_TRUE(S.usesRectangle());
  double ref = triangleSolidAngle(x, p.v[0], p.v[1], p.v[2]) + triangleSolidAngle(x, p.v[0], p.v[2], p.v[3]);
  EXPECT_NEAR(S.solidAngle() / ref, 1.0, 1e-13);
  // Every sample hits the rectangle (independent ray test).
  Rng rng(2, 2);
  for (int i = 0; i < 20000; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    ASSERT_TRUE(rayHitsPolygon(x, S.sample(u1, u2), p));
  }
  // A rectangle of Omega ~ 4e-13 sr far off-axis: sampled as two spherical triangles, whose
  // distribution is still right (6x6 sub-rectangle cells, 1e5 samples).
  Vec3 x2(0.0), c2(3.0, 2.0, 0.5), f0(2e-6, 0, 0), f1(0, 1.5e-6, 0);
  Polygon small = facing(quad(c2, c2 + f0, c2 + f0 + f1, c2 + f1), x2);
  SolidAngleSampler S2(x2, small);
  ASSERT_TRUE(S2.valid());
  EXPECT_FALSE(S2.usesRectangle());
  EXPECT_LT(S2.solidAngle(), 1e-12);
  rectCellChi2(S2, x2, c2, f0, f1, 6, 100000, 13, "solid angle sampler, tiny rectangle");
}

TEST(SolidAngleSampler, BehindOrInPlaneIsInvalid) {
  Polygon p = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));  // normal +z
  EXPECT_TRUE(SolidAngleSampler(Vec3(0.5, 0.5, 1), p).valid());
  for (Vec3 x : {Vec3(0.5, 0.5, -1), Vec3(0.5, 0.5, 0), Vec3(3, 0.5, 0)}) {
    SolidAngleSampler S(x, p);
    EXPECT_FALSE(S.valid());
    EXPECT_EQ(S.pdf(), 0.0);
    EXPECT_TRUE(isUnitFinite(S.sample(0.3, 0.6)));
  }
}

// =============================================================================================
// AliasTable
// =============================================================================================

TEST(AliasTable, Chi2AndPmf) {
  // 40 weights spanning 7 orders of magnitude, some zero. Chi-square on 1e6 samples with
  // expected counts N * w_i / sum w (the tiny ones are pooled); zero weights must get no sample.
  std::vector<double> w;
  Rng wr(21, 0);
  for (int i = 0; i < 40; ++i) w.push_back(i % 7 == 3 ? 0.0 : std::pow(10.0, -4 + 7 * wr.uniform()) * 1e-3);
  AliasTable t(w);
  ASSERT_FALSE(t.empty());
  ASSERT_EQ(t.size(), 40);
  double total = std::accumulate(w.begin(), w.end(), 0.0), psum = 0;
  for (int i = 0; i < 40; ++i) {
    EXPECT_NEAR(t.pmf(i), w[i] / total, 1e-15);
    psum += t.pmf(i);
  }
  EXPECT_NEAR(psum, 1.0, 1e-14);
  EXPECT_NEAR(t.totalWeight() / total, 1.0, 1e-14);
  const int N = 1000000;
  std::vector<double> obs(40, 0), expd(40);
  for (int i = 0; i < 40; ++i) expd[i] = N * w[i] / total;
  Rng rng(22, 0);
  double ur = 0;
  for (int s = 0; s < N; ++s) {
    double pm, uRe;
    int i = t.sample(rng.uniform(), &pm, &uRe);
    ASSERT_GE(i, 0);
    ASSERT_LT(i, 40);
    ASSERT_EQ(pm, t.pmf(i));
    ASSERT_GE(uRe, 0.0);
    ASSERT_LT(uRe, 1.0);
    obs[i] += 1;
    ur += uRe;
  }
  for (int i = 0; i < 40; ++i) {
    if (w[i] == 0) {
      EXPECT_EQ(obs[i], 0.0) << i;
    }
  }
  expectChi2(obs, expd, "alias table");
  // The remapped u is uniform: mean 1/2 within 4 standard errors sqrt(1/12/N).
  EXPECT_NEAR(ur / N, 0.5, 4 * std::sqrt(1.0 / 12 / N));
}

TEST(AliasTable, EdgeCases) {
  for (const std::vector<double>& w : {std::vector<double>{}, std::vector<double>{0.0, 0.0, 0.0}}) {
    AliasTable t(w);
    EXPECT_TRUE(t.empty());
    EXPECT_EQ(t.size(), static_cast<int>(w.size()));
    double pm = -1;
    EXPECT_EQ(t.sample(0.5, &pm), -1);
    EXPECT_EQ(pm, 0.0);
    EXPECT_EQ(t.pmf(0), 0.0);
  }
  AliasTable one({3.0});
  double pm;
  EXPECT_EQ(one.sample(0.999999, &pm), 0);
  EXPECT_EQ(pm, 1.0);
  // Huge finite weights: no overflow (the sum 3e308 is not representable).
  AliasTable huge({1e308, 1e308, 1e308});
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(huge.pmf(i), 1.0 / 3, 1e-15);
  AliasTable tiny({1e-320, 0.0, 3e-320});  // subnormal weights
  EXPECT_FALSE(tiny.empty());
  EXPECT_NEAR(tiny.pmf(0), 0.25, 1e-2);  // subnormals carry few significant bits
  EXPECT_EQ(tiny.pmf(1), 0.0);
  for (double u = 0; u < 1; u += 0.01) EXPECT_NE(tiny.sample(u), 1);
  EXPECT_THROW(AliasTable({1.0, -1.0}), Error);
  EXPECT_THROW(AliasTable({1.0, std::nan("")}), Error);
  EXPECT_THROW(AliasTable({1.0, HUGE_VAL}), Error);
}

// =============================================================================================
// Projected solid angle / point-to-polygon form factor (Lambert)
// =============================================================================================

TEST(ProjectedSolidAngle, ParallelUnitSquareAboveCentre) {
  // Point at height 1 below the centre of a parallel unit square: four corner rectangles of
  // 0.5 x 0.5, F = 4 F_corner(0.5, 0.5) = 0.2394557... (tabulated 0.239456). Closed form to
  // rounding (1e-14); the table value to its 6 decimals.
  Vec3 x(0.0), n(0, 0, 1);
  Polygon sq = facing(quad(Vec3(-0.5, -0.5, 1), Vec3(0.5, -0.5, 1), Vec3(0.5, 0.5, 1), Vec3(-0.5, 0.5, 1)), x);
  double F = pointToPolygonFormFactor(x, n, sq);
  EXPECT_NEAR(F, 4 * ffParallelCorner(0.5, 0.5), 1e-14);
  EXPECT_NEAR(F, 0.239456, 1e-6);
  EXPECT_NEAR(projectedSolidAngle(x, n, sq), kPi * 4 * ffParallelCorner(0.5, 0.5), 1e-13);
}

TEST(ProjectedSolidAngle, ClosedFormsAndLimits) {
  Vec3 x(0.0), n(0, 0, 1);
  // Below the corner of a 2 x 3 rectangle at height 1 (closed form, rounding tolerance).
  Polygon r = facing(quad(Vec3(0, 0, 1), Vec3(2, 0, 1), Vec3(2, 3, 1), Vec3(0, 3, 1)), x);
  EXPECT_NEAR(pointToPolygonFormFactor(x, n, r), ffParallelCorner(2, 3), 1e-14);
  // A 2e6 x 2e6 square at height 1 approaches the infinite plane: F = 1 - O(1/L). Exact value
  // 4 F_corner(L, L); the Lambert sum of O(1) terms is accurate to ~1e-15 absolute.
  double L = 1e6;
  Polygon big = facing(quad(Vec3(-L, -L, 1), Vec3(L, -L, 1), Vec3(L, L, 1), Vec3(-L, L, 1)), x);
  EXPECT_NEAR(pointToPolygonFormFactor(x, n, big), 4 * ffParallelCorner(L, L), 1e-13);
  EXPECT_NEAR(pointToPolygonFormFactor(x, n, big), 1.0, 2e-6);
  // Tilting the receiver by 90 degrees about x puts half of that plane below the horizon:
  // F -> 1/2 (half of the projected disk is seen).
  EXPECT_NEAR(pointToPolygonFormFactor(x, Vec3(1, 0, 0), big), 0.5, 2e-6);
  // Receiver facing away: nothing above the horizon.
  EXPECT_EQ(projectedSolidAngle(x, Vec3(0, 0, -1), r), 0.0);
  // Receiver behind the polygon (x on its back side): 0.
  EXPECT_EQ(projectedSolidAngle(Vec3(0, 0, 2), n, r), 0.0);
}

TEST(ProjectedSolidAngle, MatchesQuadrature) {
  // Against Gauss quadrature of cos cos / (pi r^2) over the part of the polygon above x's
  // horizon (64 sub-triangles x 256 points each; smooth integrand, error < 1e-12).
  Vec3 x(0.0);
  struct Case {
    Vec3 n;
    Polygon p;
    const char* what;
  } cases[] = {
      // Perpendicular rectangle, fully above the horizon.
      {Vec3(0, 0, 1), facing(quad(Vec3(-0.5, 1, 0.2), Vec3(0.7, 1, 0.2), Vec3(0.7, 1, 1.5), Vec3(-0.5, 1, 1.5)), x), "perpendicular"},
      // The same rectangle straddling the horizon.
      {Vec3(0, 0, 1), facing(quad(Vec3(-0.5, 1, -0.6), Vec3(0.7, 1, -0.6), Vec3(0.7, 1, 0.8), Vec3(-0.5, 1, 0.8)), x), "perpendicular, straddling"},
      // Generic tilted triangle, tilted receiver.
      {glm::normalize(Vec3(0.3, -0.2, 1)), facing(tri(Vec3(-0.5, -0.4, 1.2), Vec3(0.9, -0.3, 1.0), Vec3(0.1, 0.8, 1.5)), x), "tilted triangle"},
      // Triangle partly below the horizon.
      {glm::normalize(Vec3(0.1, 0, 1)), facing(tri(Vec3(1.0, -0.8, -0.6), Vec3(1.3, 0.9, -0.2), Vec3(0.8, 0.1, 1.1)), x), "triangle, straddling"},
      // Generic planar quad partly below the horizon.
      {glm::normalize(Vec3(0.2, 0.2, 1)), facing(planarQuad(Vec3(1, 1, 0), Vec3(0.7, -0.7, 0.1), Vec3(0.1, 0.05, 1), {{-0.8, -0.9}, {0.9, -0.7}, {0.7, 1.1}, {-0.6, 0.9}}), x), "quad, straddling"},
  };
  for (const Case& k : cases) {
    double ref = quadratureFormFactor(x, k.n, k.p);
    EXPECT_GT(ref, 0.01) << k.what;
    EXPECT_NEAR(pointToPolygonFormFactor(x, k.n, k.p), ref, 1e-12) << k.what;
  }
}

// =============================================================================================
// Agreement of the estimators of the paper (methods A, B, C, C-rejection) with Lambert
// =============================================================================================

namespace {
void checkAgreement(const Vec3& x, const Vec3& n, const Polygon& p, uint64_t seed, const char* what) {
  const int N = 200000;
  double psa = projectedSolidAngle(x, n, p);
  ASSERT_GT(psa, 0.0) << what;
  Vec3 pn = p.normal();
  double A = p.area();
  Rng rng(seed, 1);
  // Method A: y uniform on p (pdf 1/A): A cos+(theta_x) cos(theta_y) / r^2.
  Accum ea;
  for (int i = 0; i < N; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 w = p.sampleUniform(u1, u2) - x;
    double r2 = glm::dot(w, w), r = std::sqrt(r2);
    ea.add(A * std::max(0.0, glm::dot(n, w) / r) * std::max(0.0, -glm::dot(pn, w) / r) / r2);
  }
  // Method B: uniform in the solid angle: Omega cos+(theta_x).
  SolidAngleSampler sb(x, p);
  ASSERT_TRUE(sb.valid()) << what;
  Accum eb;
  for (int i = 0; i < N; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    eb.add(sb.solidAngle() * std::max(0.0, glm::dot(n, sb.sample(u1, u2))));
  }
  // Method C: cosine-weighted box sample: R * boxPSA, R = ray hits p (independent ray test too).
  CosineBoxSampler sc(x, n, p);
  ASSERT_TRUE(sc.valid()) << what;
  Accum ec;
  for (int i = 0; i < N; ++i) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 d = sc.sample(u1, u2);
    bool hit = sc.hitsPolygon(d);
    ASSERT_EQ(hit, rayHitsPolygon(x, d, p)) << what;
    ec.add(hit ? sc.boxProjectedSolidAngle() : 0.0);
  }
  // Method C with rejection, at most 2 tries, falling back to method B: accepted samples
  // estimate by PSA(p) (they have pdf cos/PSA(p)), the fallback by Omega cos+. Unbiased.
  Accum er;
  const double psaC = sc.polygonProjectedSolidAngle();
  for (int i = 0; i < N; ++i) {
    bool acc;
    sc.sampleRejection(rng, 2, &acc);
    if (acc) {
      er.add(psaC);
    } else {
      double u1 = rng.uniform(), u2 = rng.uniform();
      er.add(sb.solidAngle() * std::max(0.0, glm::dot(n, sb.sample(u1, u2))));
    }
  }
  // Each estimate within 4 of its own sample standard errors of Lambert's value.
  const std::pair<const char*, const Accum*> results[] = {
      {"A (area)", &ea}, {"B (solid angle)", &eb}, {"C (cosine box)", &ec}, {"C (rejection + fallback)", &er}};
  for (const auto& [name, acc] : results) {
    MeanSe m = acc->get();
    EXPECT_GT(m.se, 0.0) << what << " " << name;
    EXPECT_NEAR(m.mean, psa, 4 * m.se) << what << " " << name << ": psa " << psa;
  }
  // C's acceptance rate per try is PSA(p)/boxPSA (projected solid angles): binomial test, 4 sigma.
  const int T = 200000;
  int acc = 0;
  for (int i = 0; i < T; ++i) {
    bool a;
    sc.sampleRejection(rng, 1, &a);
    acc += a;
  }
  double pacc = sc.acceptanceProbability();
  EXPECT_NEAR(pacc, psa / sc.boxProjectedSolidAngle(), 1e-15);
  EXPECT_NEAR(double(acc) / T, pacc, 4 * std::sqrt(pacc * (1 - pacc) / T)) << what;
}
} // namespace

TEST(GatherEstimators, TriangleAboveHorizon) {
  Vec3 x(0.2, -0.1, 0.0), n = glm::normalize(Vec3(0.3, -0.2, 1));
  checkAgreement(x, n, facing(tri(Vec3(-0.5, -0.4, 1.2), Vec3(0.9, -0.3, 1.0), Vec3(0.1, 0.8, 1.5)), x), 31, "above");
}

TEST(GatherEstimators, TrianglePartlyBelowHorizon) {
  Vec3 x(0.0), n = glm::normalize(Vec3(0.1, 0, 1));
  checkAgreement(x, n, facing(tri(Vec3(1.0, -0.8, -0.6), Vec3(1.3, 0.9, -0.2), Vec3(0.8, 0.1, 1.1)), x), 32, "straddling");
}

TEST(GatherEstimators, QuadAroundThePole) {
  // A quad containing the normal direction, with one corner below the horizon.
  Vec3 x(0.0), n = glm::normalize(Vec3(0.2, 0.1, 1));
  checkAgreement(x, n, facing(poleQuad(), x), 33, "pole");
}

// =============================================================================================
// Method C: the box
// =============================================================================================

namespace {
/// Sample the box sampler and bin in global (z = cos theta, phi) cells. Expected probability of a
/// cell = int over (cell intersect box) of cos/boxPSA dw = dphi_overlap (z_hi^2 - z_lo^2) / 2 /
/// boxPSA, exact (the box's phi interval is unwrapped over the periods it may cover).
void boxChi2(const CosineBoxSampler& S, int N, uint64_t seed, const char* what) {
  const int NZ = 16, NP = 32;
  const chi2::ZPhiBins bins{NZ, NP};
  double zlo = std::sqrt(1 - S.sin2Theta2()), zhi = std::sqrt(1 - S.sin2Theta1());
  std::vector<double> obs(bins.cells(), 0), expd(bins.cells(), 0);
  double sum = 0;
  for (int i = 0; i < NZ; ++i)
    for (int k = 0; k < NP; ++k) {
      double za = std::max(double(i) / NZ, zlo), zb = std::min((i + 1.0) / NZ, zhi);
      if (zb <= za) continue;
      double pa = 2 * kPi * k / NP, pb = 2 * kPi * (k + 1) / NP, ov = 0;
      for (int w = -2; w <= 2; ++w)
        ov += std::max(0.0, std::min(pb, S.phi2() + 2 * kPi * w) - std::max(pa, S.phi1() + 2 * kPi * w));
      double e = ov * (zb * zb - za * za) / 2 / S.boxProjectedSolidAngle();
      expd[i * NP + k] = N * e;
      sum += e;
    }
  EXPECT_NEAR(sum, 1.0, 1e-12) << what;  // the box pdf integrates to 1, exactly
  Rng rng(seed, 3);
  for (int s = 0; s < N; ++s) {
    double u1 = rng.uniform(), u2 = rng.uniform();
    Vec3 d = S.sample(u1, u2);
    ASSERT_TRUE(isUnitFinite(d)) << what;
    double lz = glm::dot(d, S.normal());
    ASSERT_GE(lz, 0.0);
    // pdf() agrees with the density the cells assume.
    ASSERT_NEAR(S.pdf(d), lz / S.boxProjectedSolidAngle(), 1e-12 / S.boxProjectedSolidAngle()) << what;
    obs[bins.cellOf(lz, chi2::ZPhiBins::azimuth(glm::dot(d, S.tangent()), glm::dot(d, S.bitangent())))] += 1;
  }
  expectChi2(obs, expd, what);
}

/// Dense walk along the polygon's edges (above the horizon): the exact range of sin^2(theta)
/// and the unwrapped azimuth range of the contour, to check that the box is tight.
void boundaryRange(const CosineBoxSampler& S, const Vec3& x, const Polygon& p, double& smin, double& smax,
                   double& pmin, double& pmax) {
  smin = 1;
  smax = 0;
  const int M = 200000;
  double prev = 0, psi = 0;
  bool first = true;
  pmin = 1e300;
  pmax = -1e300;
  for (int e = 0; e < p.n; ++e)
    for (int i = 0; i < M; ++i) {
      Vec3 d = glm::normalize(p.v[e] + (double(i) / M) * (p.v[(e + 1) % p.n] - p.v[e]) - x);
      double lz = glm::dot(d, S.normal());
      if (lz < 0) continue;
      double s = 1 - lz * lz;
      smin = std::min(smin, s);
      smax = std::max(smax, s);
      double phi = std::atan2(glm::dot(d, S.bitangent()), glm::dot(d, S.tangent()));
      if (first) {
        psi = phi;
        first = false;
      } else {
        double dphi = phi - prev;
        dphi -= 2 * kPi * std::round(dphi / (2 * kPi));
        psi += dphi;
      }
      prev = phi;
      pmin = std::min(pmin, psi);
      pmax = std::max(pmax, psi);
    }
}
} // namespace

TEST(CosineBox, WrapAroundAndInteriorThetaMinimum) {
  // x at the origin, n = +z. The triangle lies around azimuth 0 (phi range wraps through 2pi),
  // and its edge b-c passes much closer to the pole than any vertex: theta1 comes from the arc.
  Vec3 x(0.0), n(0, 0, 1);
  Polygon p = facing(tri(Vec3(2.0, -0.3, 0.6), Vec3(0.3, -1.0, 1.0), Vec3(0.3, 1.0, 1.0)), x);
  CosineBoxSampler S(x, n, p);
  ASSERT_TRUE(S.valid());
  EXPECT_FALSE(S.poleInside());
  EXPECT_LT(S.phi1(), 0.0);  // the range straddles phi = 0
  EXPECT_GT(S.phi2(), 0.0);
  double smin, smax, pmin, pmax;
  boundaryRange(S, x, p, smin, smax, pmin, pmax);
  double vertexMin = 1;
  for (int i = 0; i < 3; ++i) {
    Vec3 d = glm::normalize(p.v[i] - x);
    vertexMin = std::min(vertexMin, 1 - d.z * d.z);
  }
  EXPECT_LT(smin, 0.5 * vertexMin);  // the case really has an interior minimum
  // Contains (box <= dense-walk extremes) and tight: the walk with step 1/M misses the extreme
  // by O(M^-2), and the box's safety margin is 1e-9 relative.
  EXPECT_LE(S.sin2Theta1(), smin);
  EXPECT_NEAR(S.sin2Theta1(), smin, 1e-8);
  EXPECT_GE(S.sin2Theta2(), smax);
  EXPECT_NEAR(S.sin2Theta2(), smax, 1e-8);
  EXPECT_NEAR(S.phi2() - S.phi1(), pmax - pmin, 1e-8);
  boxChi2(S, 300000, 41, "cosine box, wrap-around");
}

TEST(CosineBox, PoleInsideAndBelowHorizon) {
  Vec3 x(0.0), n = glm::normalize(Vec3(0.2, 0.1, 1));
  Polygon p = facing(poleQuad(), x);
  CosineBoxSampler S(x, n, p);
  ASSERT_TRUE(S.valid());
  EXPECT_TRUE(S.poleInside());
  EXPECT_EQ(S.sin2Theta1(), 0.0);
  EXPECT_EQ(S.sin2Theta2(), 1.0);  // the clipped polygon reaches the horizon
  EXPECT_NEAR(S.phi2() - S.phi1(), 2 * kPi, 0);
  EXPECT_NEAR(S.boxProjectedSolidAngle(), kPi, 1e-15);
  boxChi2(S, 300000, 42, "cosine box, pole inside");
}

TEST(CosineBox, BoxContainsPolygon) {
  // Directions uniform over the polygon's solid angle (method B), above the horizon, must all
  // have box pdf > 0: a miss would bias method C. Several configurations, 1e5 directions each.
  Vec3 x(0.0);
  struct Case {
    Vec3 n;
    Polygon p;
  } cases[] = {
      {Vec3(0, 0, 1), facing(tri(Vec3(2.0, -0.3, 0.6), Vec3(0.3, -1.0, 1.0), Vec3(0.3, 1.0, 1.0)), x)},
      {glm::normalize(Vec3(0.1, 0, 1)), facing(tri(Vec3(1.0, -0.8, -0.6), Vec3(1.3, 0.9, -0.2), Vec3(0.8, 0.1, 1.1)), x)},
      {glm::normalize(Vec3(0.2, 0.1, 1)), facing(poleQuad(), x)},
      // Edge passing within 1e-6 rad of the pole (pole outside).
      {Vec3(0, 0, 1), facing(tri(Vec3(1e-6, -1, 1), Vec3(1e-6, 1, 1), Vec3(1, 0, 0.5)), x)},
      // Polygon touching the pole with a vertex.
      {Vec3(0, 0, 1), facing(tri(Vec3(0, 0, 1), Vec3(1, -0.5, 0.7), Vec3(1, 0.5, 0.7)), x)},
      // Small, far, near the horizon at azimuth ~ pi (where atan2 jumps).
      {Vec3(0, 0, 1), facing(tri(Vec3(-10, 0.001, 0.01), Vec3(-10, -0.002, 0.012), Vec3(-10, 0.0, 0.03)), x)},
  };
  int c = 0;
  for (const Case& k : cases) {
    CosineBoxSampler S(x, k.n, k.p);
    ASSERT_TRUE(S.valid()) << c;
    SolidAngleSampler B(x, k.p);
    ASSERT_TRUE(B.valid()) << c;
    Rng rng(50 + c, 0);
    int outside = 0, above = 0;
    for (int i = 0; i < 100000; ++i) {
      double u1 = rng.uniform(), u2 = rng.uniform();
      Vec3 d = B.sample(u1, u2);
      if (glm::dot(d, S.normal()) <= 0) continue;
      ++above;
      outside += S.pdf(d) == 0.0;
      EXPECT_TRUE(S.hitsPolygon(d));
    }
    EXPECT_GT(above, 1000) << c;
    EXPECT_EQ(outside, 0) << c;
    ++c;
  }
}

TEST(CosineBox, RejectionChi2) {
  // Accepted rejection samples have pdf cos/PSA(j) over j above the horizon. Cells: 8x8
  // barycentric sub-triangles of j; expected probability PSA(cell)/PSA(j) from Lambert (checked
  // against quadrature above; cells below the horizon have 0 and must stay empty). The cells'
  // PSAs must add up to PSA(j).
  Vec3 x(0.0), n = glm::normalize(Vec3(0.1, 0, 1));
  Polygon p = facing(tri(Vec3(1.0, -0.8, -0.6), Vec3(1.3, 0.9, -0.2), Vec3(0.8, 0.1, 1.1)), x);
  CosineBoxSampler S(x, n, p);
  ASSERT_TRUE(S.valid());
  double psa = S.polygonProjectedSolidAngle();
  EXPECT_NEAR(psa, projectedSolidAngle(x, n, p), 1e-15);
  TriGrid g{p.v[0], p.v[1], p.v[2], 8};
  std::vector<double> obs(g.cells(), 0), expd(g.cells(), 0);
  double sum = 0;
  for (int id = 0; id < g.cells(); ++id) {
    Vec3 p0, p1, p2;
    if (g.cellTriangle(id, p0, p1, p2)) sum += expd[id] = projectedSolidAngle(x, n, tri(p0, p1, p2));
  }
  EXPECT_NEAR(sum / psa, 1.0, 1e-12);
  const int N = 150000;
  for (double& e : expd) e *= N / sum;
  Rng rng(61, 0);
  int rejectedAll = 0, outside = 0;
  for (int s = 0; s < N; ++s) {
    bool acc;
    Vec3 d = S.sampleRejection(rng, 1000, &acc);
    if (!acc) {
      ++rejectedAll;
      continue;
    }
    double l1, l2;
    int id = baryFromDir(x, d, g.a, g.b, g.c, l1, l2) ? g.cellOf(l1, l2) : -1;
    if (id < 0) {
      ++outside;
      continue;
    }
    obs[id] += 1;
  }
  EXPECT_EQ(rejectedAll, 0);  // P = (1 - pacc)^1000, pacc ~ 0.3
  EXPECT_EQ(outside, 0);
  expectChi2(obs, expd, "cosine box, rejection");
}

// A badly formed bounding region: a sliver whose arc runs from near the pole to near the horizon
// across 172 degrees of azimuth. Its (theta, phi) box is most of half the hemisphere, the sliver
// a few 1e-4 of it. Rejection must stop after maxTries tries (4 outputs of the generator each:
// two uniforms of two outputs), and the estimator "an accepted direction gives PSA(p), else an
// independent method-B draw" must still be unbiased.
TEST(CosineBox, BadlyFormedBoxIsBoundedAndUnbiased) {
  Vec3 x(0.0), n(0, 0, 1);
  auto dir = [](double th, double ph) {
    return Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  const Vec3 a = dir(0.1, 0.0), b = dir(1.4, 3.0), w = glm::normalize(glm::cross(a, b));
  const Polygon p = facing(tri(a, b, b + 1e-3 * w), x);
  CosineBoxSampler C(x, n, p);
  ASSERT_TRUE(C.valid());
  const double pacc = C.acceptanceProbability(), psa = projectedSolidAngle(x, n, p);
  EXPECT_GT(pacc, 0.0);
  EXPECT_LT(pacc, 1e-3);  // the box is badly formed
  SolidAngleSampler B(x, p);
  ASSERT_TRUE(B.valid());
  const int kTries = 16, N = 400000;
  Rng rng(83, 0);
  Accum est;
  int accepted = 0;
  for (int i = 0; i < N; ++i) {
    Rng before = rng;
    bool acc;
    const Vec3 d = C.sampleRejection(rng, kTries, &acc);
    ASSERT_TRUE(isUnitFinite(d));
    if (acc) {
      ++accepted;
      ASSERT_TRUE(rayHitsPolygon(x, d, p));
      est.add(C.polygonProjectedSolidAngle());
    } else {
      // Exactly kTries tries were made: the generator moved on by 4 kTries outputs.
      before.advance(4 * kTries);
      ASSERT_EQ(before.next(), Rng(rng).next());
      double u1 = rng.uniform(), u2 = rng.uniform();
      est.add(B.solidAngle() * std::max(0.0, glm::dot(n, B.sample(u1, u2))));
    }
  }
  // Acceptance 1 - (1 - pacc)^kTries, binomial, 4 sigma; the estimate within 4 standard errors.
  const double q = 1 - std::pow(1 - pacc, kTries);
  EXPECT_NEAR(double(accepted) / N, q, 4 * std::sqrt(q * (1 - q) / N));
  const MeanSe m = est.get();
  EXPECT_NEAR(m.mean, psa, 4 * m.se) << "psa " << psa << ", accepted " << accepted;
  // The fall-back must be an independent draw: reusing the last rejected direction (which
  // missed p) would estimate 0 for every fall-back, a bias of -(1 - q) psa, far outside.
  EXPECT_GT((1 - q) * psa, 20 * m.se);
}

// =============================================================================================
// Robustness
// =============================================================================================

TEST(SamplingRobustness, PointInPlaneOrDegenerate) {
  Vec3 n(0, 0, 1);
  Polygon sq = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));  // normal +z
  // x in the polygon's plane (inside, on an edge, at a vertex, outside): all report 0 / invalid.
  for (Vec3 x : {Vec3(0.5, 0.5, 0), Vec3(1, 0.5, 0), Vec3(1, 1, 0), Vec3(2, 0.5, 0)}) {
    EXPECT_EQ(projectedSolidAngle(x, n, sq), 0.0);
    EXPECT_FALSE(SolidAngleSampler(x, sq).valid());
    CosineBoxSampler C(x, n, sq);
    EXPECT_FALSE(C.valid());
    EXPECT_TRUE(isUnitFinite(C.sample(0.5, 0.5)));
    EXPECT_EQ(C.pdf(Vec3(0, 0, 1)), 0.0);
  }
  // Degenerate polygons: collinear triangle, a point, a quad collapsed to a segment.
  Vec3 x(0.3, 0.2, 1);
  for (const Polygon& p : {tri(Vec3(0.0), Vec3(1, 0, 0), Vec3(2, 0, 0)), tri(Vec3(1, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 0)),
                           quad(Vec3(0.0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0.0))}) {
    double f = projectedSolidAngle(x, n, p);
    EXPECT_TRUE(std::isfinite(f));
    EXPECT_EQ(f, 0.0);
    SolidAngleSampler S(x, p);
    EXPECT_FALSE(S.valid());
    EXPECT_TRUE(isUnitFinite(S.sample(0.2, 0.7)));
    EXPECT_FALSE(CosineBoxSampler(x, n, p).valid());
  }
  // A quad with a repeated vertex is a triangle: still valid, same solid angle.
  Polygon qt = facing(quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), x);
  Polygon tt = facing(tri(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)), x);
  SolidAngleSampler Sq(x, qt), St(x, tt);
  ASSERT_TRUE(Sq.valid());
  EXPECT_NEAR(Sq.solidAngle(), St.solidAngle(), 1e-15);
  EXPECT_NEAR(projectedSolidAngle(x, n, qt), projectedSolidAngle(x, n, tt), 1e-15);
  // A zero normal for the receiver.
  EXPECT_EQ(projectedSolidAngle(x, Vec3(0.0), tt), 0.0);
  EXPECT_FALSE(CosineBoxSampler(x, Vec3(0.0), tt).valid());
}

TEST(SamplingRobustness, PointExtremelyClose) {
  // x at h = 1e-9 in front of a unit square [0,1]^2 (normal +z), x's normal n = -z (facing it). Exact values from the
  // corner formula with X, Y ~ 1e9: F = 1 - O(h) above the centre, 1/2 above an edge midpoint,
  // 1/4 above a corner. The Lambert sum has O(1) terms: rounding tolerance 1e-12.
  const double h = 1e-9;
  Vec3 n(0, 0, -1);
  Polygon sq = quad(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0));
  auto corner = [h](double X, double Y) { return ffParallelCorner(X / h, Y / h); };
  struct Case {
    Vec3 x;
    double F;
  } cases[] = {
      {Vec3(0.5, 0.5, h), 4 * corner(0.5, 0.5)},
      {Vec3(0.5, 0.0, h), 2 * corner(0.5, 1.0)},
      {Vec3(0.0, 0.0, h), corner(1.0, 1.0)},
      {Vec3(0.3, 0.8, h), corner(0.3, 0.8) + corner(0.7, 0.8) + corner(0.3, 0.2) + corner(0.7, 0.2)},
  };
  for (const Case& k : cases) {
    EXPECT_NEAR(pointToPolygonFormFactor(k.x, n, sq), k.F, 1e-12);
    // Method B: solid angle close to that of the corresponding part of the plane, samples hit.
    SolidAngleSampler S(k.x, sq);
    ASSERT_TRUE(S.valid());
    EXPECT_TRUE(std::isfinite(S.solidAngle()));
    EXPECT_LE(S.solidAngle(), 2 * kPi);
    // Method C: valid, samples finite; its estimate is unbiased (checked loosely here: the box
    // is the hemisphere or a part of it, the acceptance probability PSA/boxPSA is in (0,1]).
    CosineBoxSampler C(k.x, n, sq);
    ASSERT_TRUE(C.valid());
    EXPECT_GT(C.acceptanceProbability(), 0.0);
    EXPECT_LE(C.acceptanceProbability(), 1.0 + 1e-12);
    Rng rng(71, 0);
    int miss = 0;
    for (int i = 0; i < 20000; ++i) {
      double u1 = rng.uniform(), u2 = rng.uniform();
      Vec3 d = S.sample(u1, u2);
      ASSERT_TRUE(isUnitFinite(d));
      miss += !rayHitsPolygon(k.x, d, sq);
      ASSERT_TRUE(isUnitFinite(C.sample(u1, u2)));
    }
    EXPECT_EQ(miss, 0);
  }
  // Above the centre: four corner rectangles 0.5 x 0.5, each atan(XY / (h sqrt(X^2+Y^2+h^2)))
  // = pi/2 - 2.8e-9 (the asin form 4 asin(1/(1+4h^2)) would round to 2pi). Rounding tolerance.
  SolidAngleSampler Sc(Vec3(0.5, 0.5, h), sq);
  EXPECT_NEAR(Sc.solidAngle(), 4 * std::atan(0.25 / (h * std::sqrt(0.5 + h * h))), 2e-15);
  EXPECT_LT(Sc.solidAngle(), 2 * kPi - 1e-8);
  EXPECT_TRUE(Sc.usesRectangle());
  EXPECT_NEAR(Sc.solidAngle(), nearFieldSolidAngle(sq, Vec3(0.5, 0.5, 0), h), 2e-15);
  // The same near-field reference (error O(h^3) ~ 1e-27) for a triangle, and for a general quad
  // with x above a point of its diagonal v0-v2 (the sampler must split along v1-v3: splitting
  // along v0-v2 loses ~eps/h = 1e-7).
  Polygon t = tri(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
  SphericalTriangle T(Vec3(0.2, 0.2, h), t.v[0], t.v[1], t.v[2]);
  ASSERT_TRUE(T.valid());
  EXPECT_NEAR(T.solidAngle(), nearFieldSolidAngle(t, Vec3(0.2, 0.2, 0), h), 2e-15);
  Polygon g = quad(Vec3(0, 0, 0), Vec3(1.2, -0.1, 0), Vec3(1.0, 0.9, 0), Vec3(-0.2, 0.7, 0));
  Vec3 f = g.v[0] + 0.3 * (g.v[2] - g.v[0]);
  SolidAngleSampler Sg(f + Vec3(0, 0, h), g);
  ASSERT_TRUE(Sg.valid());
  EXPECT_FALSE(Sg.usesRectangle());
  EXPECT_NEAR(Sg.solidAngle(), nearFieldSolidAngle(g, f, h), 4e-15);
  EXPECT_NEAR(projectedSolidAngle(f + Vec3(0, 0, h), n, g), kPi, 1e-8);  // F = 1 - O(h)
}

TEST(SamplingRobustness, SolidAnglesNeedDouble) {
  // A 1e-5 x 0.7e-5 rectangle at distance 1, at coordinates of order 1, seen from above a corner
  // (x's foot on it): Omega = atan(XY / (h sqrt(X^2 + Y^2 + h^2))) in closed form, as the sum of
  // the solid angles of its two triangles. The evaluation keeps a relative error ~eps r/a with
  // r/a = 1e5: ~1e-11 in double, ~1e-3 in float (points and arithmetic). Measured: 3.6e-12, 2.7e-4.
  // Asserted: double within 1e-9; float more than 1e-4 off, so that computing in float would fail
  // the first check by far.
  const double X = 1e-5, Y = 0.7e-5, h = 1.0;
  const Vec3 c0(0.71, 0.23, 1.13), x = c0 - Vec3(0, 0, h);
  const Vec3 c1 = c0 + Vec3(X, 0, 0), c2 = c0 + Vec3(X, Y, 0), c3 = c0 + Vec3(0, Y, 0);
  const double exact = std::atan(X * Y / (h * std::sqrt(X * X + Y * Y + h * h)));
  const double d = triangleSolidAngle(x, c0, c1, c2) + triangleSolidAngle(x, c0, c2, c3);
  EXPECT_NEAR(d / exact, 1.0, 1e-9);
  const glm::vec3 xf(x), f0(c0), f1(c1), f2(c2), f3(c3);
  const float f = triangleSolidAngleIn<float>(xf, f0, f1, f2) + triangleSolidAngleIn<float>(xf, f0, f2, f3);
  EXPECT_GT(std::fabs(double(f) / exact - 1.0), 1e-4) << "float: " << f << ", exact " << exact;
  if (getenv("RG_VERBOSE"))
    printf("relative error: double %.2e, float %.2e\n", d / exact - 1, double(f) / exact - 1);
}

TEST(SamplingRobustness, LargeCoordinates) {
  // The agreement configuration moved by ~1e6: input rounding is 1e6 * 2^-53 ~ 1e-10 on O(1)
  // geometry, so everything agrees with the untranslated values to ~1e-9 relative.
  Vec3 x(0.2, -0.1, 0.0), n = glm::normalize(Vec3(0.3, -0.2, 1)), off(1e6, -2e6, 1.5e6);
  Polygon p = facing(tri(Vec3(-0.5, -0.4, 1.2), Vec3(0.9, -0.3, 1.0), Vec3(0.1, 0.8, 1.5)), x);
  Polygon q = facing(poleQuad(), x);
  for (const Polygon& poly : {p, q}) {
    Polygon pt = translated(poly, off);
    Vec3 xt = x + off;
    double f0 = projectedSolidAngle(x, n, poly), f1 = projectedSolidAngle(xt, n, pt);
    EXPECT_NEAR(f1 / f0, 1.0, 1e-8);
    SolidAngleSampler S0(x, poly), S1(xt, pt);
    ASSERT_TRUE(S1.valid());
    EXPECT_NEAR(S1.solidAngle() / S0.solidAngle(), 1.0, 1e-8);
    CosineBoxSampler C0(x, n, poly), C1(xt, n, pt);
    ASSERT_TRUE(C1.valid());
    EXPECT_NEAR(C1.boxProjectedSolidAngle() / C0.boxProjectedSolidAngle(), 1.0, 1e-8);
    Rng rng(81, 0);
    for (int i = 0; i < 20000; ++i) {
      double u1 = rng.uniform(), u2 = rng.uniform();
      Vec3 d0 = S0.sample(u1, u2), d1 = S1.sample(u1, u2);
      ASSERT_TRUE(isUnitFinite(d1));
      ASSERT_LT(glm::length(d1 - d0), 1e-8);
      Vec3 c0 = C0.sample(u1, u2), c1 = C1.sample(u1, u2);
      ASSERT_LT(glm::length(c1 - c0), 1e-8);
      ASSERT_EQ(C1.hitsPolygon(c1), rayHitsPolygon(xt, c1, pt));
    }
  }
  // A unit square at distance r = 1e4, 1e6, 1e8, slightly off-axis, tilted receiver: F against
  // the far-field value A cos(theta_x) cos(theta_y) / (pi r^2), whose own relative error is
  // O((size/r)^2) (~1e-8 at r = 1e4). Lambert's edge terms are O(size/r) and cancel to
  // O((size/r)^2); with cross products formed as P x (Q - P) the result keeps ~eps r/size (2e-8
  // at 1e8), where P x Q would give eps (r/size)^2 (12% at 1e8). The solid angle (Van
  // Oosterom-Strackee) stays at rounding level.
  Vec3 nr = glm::normalize(Vec3(0.1, 0.2, 1));
  for (double r : {1e4, 1e6, 1e8}) {
    Vec3 c(0.3 * r, -0.2 * r, r);
    Polygon sq = facing(quad(c + Vec3(-0.5, -0.5, 0), c + Vec3(0.5, -0.5, 0), c + Vec3(0.5, 0.5, 0), c + Vec3(-0.5, 0.5, 0)), Vec3(0.0));
    double d = glm::length(c);
    Vec3 w = c / d;
    double farF = w.z * glm::dot(nr, w) / (kPi * d * d), tol = 10 * 2.2e-16 * d + 2 / (d * d);
    EXPECT_NEAR(pointToPolygonFormFactor(Vec3(0.0), nr, sq) / farF, 1.0, tol) << r;
    SolidAngleSampler Sf(Vec3(0.0), sq);
    ASSERT_TRUE(Sf.valid()) << r;
    EXPECT_NEAR(Sf.solidAngle() / (w.z / (d * d)), 1.0, 1e-14 + 2 / (d * d)) << r;
    CosineBoxSampler Cf(Vec3(0.0), nr, sq);
    ASSERT_TRUE(Cf.valid()) << r;
    EXPECT_GT(Cf.acceptanceProbability(), 0.05) << r;  // the box stays tight around it
    EXPECT_LE(Cf.acceptanceProbability(), 1.0) << r;
  }
}
