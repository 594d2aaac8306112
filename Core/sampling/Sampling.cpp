// Sampling library of the RadGather Core. See Sampling.h for the interface and references.
#include "sampling/Sampling.h"
#include "Error.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace rg {

namespace {

constexpr double kOneMinusEpsilon = 0x1.fffffffffffffp-1;  // largest double below 1

/// Clamp a random input into [0,1); NaN maps to 0.
inline double clampU(double u) {
  if (!(u > 0.0)) return 0.0;
  return u < 1.0 ? u : kOneMinusEpsilon;
}

inline double safeSqrt(double v) { return std::sqrt(v > 0.0 ? v : 0.0); }

inline bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

inline Vec3 safeNormalize(const Vec3& v, const Vec3& fallback) {
  double l = glm::length(v);
  return (l > 0.0 && std::isfinite(l)) ? v / l : fallback;
}



// Cross products of two vertex vectors P, Q of a polygon far from x (|P| ~ r, size a << r) are
// formed as P x (Q - P): the products then have the magnitude of the result and the evaluation is
// exact for the rounded vertices (Q - P is exact for nearby P, Q), so results keep a relative
// error ~eps r/a. P x Q directly cancels products of size r^2 to a result of size r a, an error
// eps r/a in each term; Lambert's terms are O(a/r) and cancel to an O((a/r)^2) sum, which turns
// that into eps (r/a)^2 (12% for a/r = 1e-8).

/// y1/sqrt(c2 + y1^2) - y0/sqrt(c2 + y0^2) for y0 < y1, dy = y1 - y0, without cancellation: for
/// y0, y1 of the same sign the two ratios are close, and
/// y1 R0 - y0 R1 = (y1^2 R0^2 - y0^2 R1^2) / (y1 R0 + y0 R1) = c2 dy (y0 + y1) / (y1 R0 + y0 R1).
double sineDifference(double y0, double y1, double dy, double c2) {
  double R0 = std::sqrt(c2 + y0 * y0), R1 = std::sqrt(c2 + y1 * y1);
  if (!(y0 * y1 > 0.0)) return y1 / R1 - y0 / R0;  // opposite signs: the terms add
  return c2 * dy * (y0 + y1) / ((y1 * R0 + y0 * R1) * R0 * R1);
}


} // namespace


// =============================================================================================
// Cosine-weighted hemisphere
// =============================================================================================

Vec3 sampleCosineHemisphere(double u1, double u2) {
  // Concentric map of the square onto the unit disk (Shirley & Chiu 1997): wedge by wedge, so
  // the map is continuous, area preserving up to a constant and has low distortion.
  double a = 2.0 * clampU(u1) - 1.0, b = 2.0 * clampU(u2) - 1.0;
  if (a == 0.0 && b == 0.0) return Vec3(0, 0, 1);
  double r, phi;
  if (std::fabs(a) > std::fabs(b)) {
    r = a;
    phi = (kPi / 4.0) * (b / a);
  } else {
    r = b;
    phi = kPi / 2.0 - (kPi / 4.0) * (a / b);
  }
  // Malley's method: a uniform point on the disk lifted to the hemisphere is cosine
  // distributed. 1 - r^2 is formed as (1-|r|)(1+|r|).
  double ar = std::fabs(r);
  double z = safeSqrt((1.0 - ar) * (1.0 + ar));
  return Vec3(r * std::cos(phi), r * std::sin(phi), z);
}

double cosineHemispherePdf(double cosTheta) { return cosTheta > 0.0 ? cosTheta / kPi : 0.0; }

// =============================================================================================
// Spherical triangles
// =============================================================================================


// Derivation of the sampling step (Arvo 1995, section 2, rewritten).
// Let A, B, C be the unit vertex directions, alpha the interior angle at A, c the arc AB and
// Ah = u1 * Omega the area of the sub-triangle (A, B, C') with C' on the arc AC. Arvo shows
// (angle-sum and cosine rules of the sub-triangle) that its angle betaH at B satisfies
//   cos(betaH) : sin(betaH) = -v : u,  with  u = cos(Ah - alpha) - cos(alpha),
//                                             v = sin(Ah - alpha) + sin(alpha) cos(c),
// and the four-part cotangent formula then gives the arc bH = AC':
//   cot(bH) = (cos c cos alpha + sin alpha cot betaH) / sin c,
// i.e. bH = atan2(u sin c, u cos c cos alpha - v sin alpha). (u >= 0 because every interior
// angle exceeds Omega/2, from beta + gamma < pi + alpha.) Written that way, the denominator
// cancels badly for small triangles (two O(Ah) terms leave an O(c^2) result). Sum-to-product
// identities remove the cancellation:
//   u = 2 sin(Ah/2) sin(alpha - Ah/2),
//   u cos c cos alpha - v sin alpha = 2 sin^2(c/2) (sin^2 alpha - u cos alpha) - 2 sin^2(Ah/2).
// Arvo's original q = cos(bH) followed by sqrt(1 - q^2) loses half the digits near q = 1; the
// atan2 form does not. The second step (uniform cos along the arc B C') uses
// 1 - B.C' = |C' - B|^2 / 2, with C' - B assembled from A - B, so no "1 - cos" is ever
// evaluated as a difference: every quantity keeps a relative accuracy ~eps/(angular size),
// the same as the unit-vector directions carry anyway.

SphericalTriangle::SphericalTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  Vec3 ra = a - x, rb = b - x, rc = c - x;
  double la = glm::length(ra), lb = glm::length(rb), lc = glm::length(rc);
  if (!(la > 0.0 && lb > 0.0 && lc > 0.0) || !std::isfinite(la + lb + lc)) {
    A_ = B_ = safeNormalize((ra + rb + rc), Vec3(0, 0, 1));
    return;
  }
  omega_ = triangleSolidAngle(x, a, b, c);
  A_ = ra / la;
  B_ = rb / lb;
  Vec3 eAB = b - a, eAC = c - a;
  AminusB_ = A_ - B_;  // absolute error ~eps, like the unit directions themselves
  sin2HalfC_ = 0.25 * glm::dot(AminusB_, AminusB_);       // |A - B| = 2 sin(c/2)
  sinC_ = glm::length(glm::cross(A_, AminusB_));          // |A x B| = |A x (A - B)|
  // Interior angle at A: the angle between the planes (x,A,B) and (x,A,C), i.e. between
  // nAB = ra x rb and nAC = ra x rc; |nAB x nAC| = la |det(ra, rb, rc)|.
  Vec3 nAB = glm::cross(ra, eAB), nAC = glm::cross(ra, eAC);
  double det = glm::dot(ra, glm::cross(eAB, eAC));
  double ys = la * std::fabs(det), xs = glm::dot(nAB, nAC);
  double hs = std::hypot(ys, xs);
  if (hs > 0.0) {
    sinAlpha_ = ys / hs;
    cosAlpha_ = xs / hs;
  }
  alpha_ = std::atan2(ys, xs);
  // Unit tangent at A along the arc towards C: the part of (c - a) orthogonal to A.
  Vec3 tC = eAC - glm::dot(eAC, A_) * A_;
  double tl = glm::length(tC);
  if (tl > 0.0) eAC_ = tC / tl;
  arcB_ = std::atan2(glm::length(nAC), glm::dot(ra, rc));  // arc AC (|ra x rc| = |ra x eAC|)
  valid_ = omega_ >= kMinSolidAngle && std::isfinite(omega_) && sinC_ > 0.0 && tl > 0.0 &&
           sinAlpha_ > 0.0 && finite(AminusB_) && finite(eAC_) && std::isfinite(alpha_ + arcB_);
  if (!valid_) {
    A_ = B_ = safeNormalize(A_ + B_ + rc / lc, Vec3(0, 0, 1));
  }
}

Vec3 SphericalTriangle::sample(double u1, double u2) const {
  if (!valid_) return A_;
  u1 = clampU(u1);
  u2 = clampU(u2);
  // Step 1: the sub-triangle (A, B, C') of area Ah = u1*Omega; C' on the arc AC at arc bH.
  double Ah = u1 * omega_;
  double sh = std::sin(0.5 * Ah);
  double u = std::max(0.0, 2.0 * sh * std::sin(alpha_ - 0.5 * Ah));
  double num = u * sinC_;
  double den = 2.0 * sin2HalfC_ * (sinAlpha_ * sinAlpha_ - u * cosAlpha_) - 2.0 * sh * sh;
  double bH = std::min(std::atan2(num, den), arcB_);
  // D = C' - B with C' = cos(bH) A + sin(bH) e: (A - B) - 2 sin^2(bH/2) A + sin(bH) e.
  double sb = std::sin(0.5 * bH);
  Vec3 D = AminusB_ - (2.0 * sb * sb) * A_ + std::sin(bH) * eAC_;
  double D2 = glm::dot(D, D);
  // Step 2: cos(theta) uniform in [B.C', 1] along the arc from B to C', theta measured from B.
  // The tangent at B towards C' is C' - (C'.B) B = D + (|D|^2/2) B (since B.D = -|D|^2/2).
  Vec3 perp = D + (0.5 * D2) * B_;
  double pl = glm::length(perp);
  if (!(pl > 0.0)) return B_;
  double w = u2 * 0.5 * D2;  // 1 - cos(theta)
  Vec3 dir = (1.0 - w) * B_ + safeSqrt(w * (2.0 - w)) * (perp / pl);
  return safeNormalize(dir, B_);
}

// =============================================================================================
// Spherical rectangles
// =============================================================================================

// Notation (Urena et al. 2013, section 3): in the frame (xAxis, yAxis, z) of the rectangle with
// x at the origin and the rectangle in the plane z = -h, the rectangle is [x0,x1] x [y0,y1].
// The signed solid angle of [0,X] x [0,Y] is F(X,Y) = atan(XY / (h sqrt(X^2+Y^2+h^2))), so the
// strip [0,X] x [y0,y1] has G(X) = F(X,y1) - F(X,y0), and the corner angles of the paper give
// k = 2pi - g2 - g3 = pi + G(x0). The paper's au = u*S + k is therefore pi + gamma with
// gamma = G(x0) + u*S = G(xu), and its chain fu -> cu -> xu simplifies, using n0 = (0, z0, -y0)/r0
// (so b0^2 - 1 = -(n0.y)^2), to
//   xu = h sin(gamma) / sqrt(N^2 - (n0.y)^2 sin^2(gamma)),  N = b0 cos(gamma) + b1,
// with b0 = -y0/r0, b1 = y1/r1, r_i = sqrt(y_i^2 + h^2): no clamping of cu, no division by
// sin(au). For a rectangle far along y (y0, y1 of one sign), b0 ~ -b1 ~ -+1 and N cancels; it is
// formed as (b0 + b1) - 2 b0 sin^2(gamma/2) with b0 + b1 = y1/r1 - y0/r0 from sineDifference.
// The same difference appears in G(x0).
// The second coordinate is Urena's: hv = lerp(u2, h0, h1) with h_i = y_i/sqrt(d^2 + y_i^2),
// yv = hv d / sqrt(1 - hv^2), where 1 - hv and 1 + hv are interpolated from complements computed
// without cancellation (needed, again, when the rectangle is far along y).

SphericalRectangle::SphericalRectangle(const Vec3& x, const Vec3& corner, const Vec3& edge0,
                                       const Vec3& edge1) {
  double exl = glm::length(edge0);
  Vec3 zc = glm::cross(edge0, edge1);
  double zl = glm::length(zc);
  if (!(exl > 0.0 && zl > 0.0) || !std::isfinite(exl + zl)) return;
  xAxis_ = edge0 / exl;
  Vec3 zAxis = zc / zl;
  yAxis_ = glm::cross(zAxis, xAxis_);
  double eyl = glm::dot(edge1, yAxis_);  // > 0: edge1 projected orthogonally to edge0
  Vec3 d = corner - x;
  x0_ = glm::dot(d, xAxis_);
  y0_ = glm::dot(d, yAxis_);
  double z0 = glm::dot(d, zAxis);
  w_ = z0 * zAxis;
  h_ = std::fabs(z0);
  x1_ = x0_ + exl;
  y1_ = y0_ + eyl;
  if (!(h_ > 0.0) || !(eyl > 0.0)) return;
  // Total solid angle. With x's foot inside the rectangle, the inclusion-exclusion of the corner
  // closed form F(X,Y) = atan(XY / (h sqrt(X^2+Y^2+h^2))) adds four positive terms (no
  // cancellation, accurate even for x extremely close: two triangles would split along a
  // diagonal passing under x, where Van Oosterom-Strackee's denominator cancels). Otherwise the
  // inclusion-exclusion would cancel (small, distant rectangles) and two Van Oosterom-Strackee
  // triangles are accurate.
  if (x0_ < 0.0 && x1_ > 0.0 && y0_ < 0.0 && y1_ > 0.0) {
    auto F = [this](double X, double Y) {
      return std::atan(std::fabs(X * Y) / (h_ * std::sqrt(X * X + Y * Y + h_ * h_)));
    };
    S_ = F(x0_, y0_) + F(x1_, y0_) + F(x1_, y1_) + F(x0_, y1_);
  } else {
    const Vec3 o(0.0);
    Vec3 v00(x0_, y0_, -h_), v10(x1_, y0_, -h_), v11(x1_, y1_, -h_), v01(x0_, y1_, -h_);
    S_ = triangleSolidAngle(o, v00, v10, v11) + triangleSolidAngle(o, v00, v11, v01);
  }
  double r0 = std::hypot(y0_, h_);
  b0_ = -y0_ / r0;
  bsum_ = sineDifference(y0_, y1_, eyl, h_ * h_);  // b0 + b1
  n0y2_ = (h_ / r0) * (h_ / r0);
  // G(x0) = atan(p1) - atan(p0) = atan2(p1 - p0, 1 + p0 p1) (exact: the difference is in
  // (-pi,pi)), p_i = x0 y_i / (h R_i), R_i = sqrt(x0^2 + y_i^2 + h^2).
  double c2 = x0_ * x0_ + h_ * h_;
  double R0 = std::sqrt(c2 + y0_ * y0_), R1 = std::sqrt(c2 + y1_ * y1_);
  double p0 = x0_ * y0_ / (h_ * R0), p1 = x0_ * y1_ / (h_ * R1);
  G0_ = std::atan2((x0_ / h_) * sineDifference(y0_, y1_, eyl, c2), 1.0 + p0 * p1);
  valid_ = S_ >= kMinSolidAngle && std::isfinite(S_ + G0_ + b0_ + bsum_ + n0y2_) &&
           std::isfinite(x1_ + y1_);
}

Vec3 SphericalRectangle::sample(double u1, double u2) const {
  if (!valid_) {
    return safeNormalize(w_ + (0.5 * (x0_ + x1_)) * xAxis_ + (0.5 * (y0_ + y1_)) * yAxis_, Vec3(0, 0, 1));
  }
  u1 = clampU(u1);
  u2 = clampU(u2);
  // Abscissa: the strip [x0, xu] holds the fraction u1 of the solid angle.
  double g = G0_ + u1 * S_;
  double sg = std::sin(g), sh = std::sin(0.5 * g);
  double N = bsum_ - 2.0 * b0_ * sh * sh;  // b0 cos(g) + b1
  double q = N * N - n0y2_ * sg * sg;
  double xu = (N > 0.0 && q > 0.0) ? h_ * sg / std::sqrt(q) : (sg > 0.0 ? x1_ : x0_);
  xu = std::min(std::max(xu, x0_), x1_);
  // Ordinate: uniform in the sine of the elevation along the line x = xu.
  double d2 = xu * xu + h_ * h_, d = std::sqrt(d2);
  auto elevation = [d2](double y, double& s, double& oneMinus, double& onePlus) {
    double R = std::sqrt(d2 + y * y);
    s = y / R;
    if (y >= 0.0) {
      oneMinus = d2 / (R * (R + y));
      onePlus = 1.0 + s;
    } else {
      oneMinus = 1.0 - s;
      onePlus = d2 / (R * (R - y));
    }
  };
  double s0, om0, op0, s1, om1, op1;
  elevation(y0_, s0, om0, op0);
  elevation(y1_, s1, om1, op1);
  double hv = s0 + u2 * (s1 - s0);
  double omv = om0 + u2 * (om1 - om0), opv = op0 + u2 * (op1 - op0);
  double q2 = omv * opv;  // 1 - hv^2
  double yv = q2 > 0.0 ? hv * d / std::sqrt(q2) : (hv > 0.0 ? y1_ : y0_);
  yv = std::min(std::max(yv, y0_), y1_);
  return safeNormalize(xu * xAxis_ + yv * yAxis_ + w_, safeNormalize(w_, Vec3(0, 0, 1)));
}

bool SphericalRectangle::isRectangle(const Polygon& q, double relTol) {
  if (q.n != 4) return false;
  Vec3 e0 = q.v[1] - q.v[0], e1 = q.v[3] - q.v[0];
  double l0 = glm::length(e0), l1 = glm::length(e1);
  if (!(l0 > 0.0 && l1 > 0.0) || !std::isfinite(l0 + l1)) return false;
  if (std::fabs(glm::dot(e0, e1)) > relTol * l0 * l1) return false;
  if (glm::length(q.v[2] - (q.v[1] + e1)) > relTol * std::max(l0, l1)) return false;
  return true;
}

// =============================================================================================
// SolidAngleSampler (method B)
// =============================================================================================

SolidAngleSampler::SolidAngleSampler(const Vec3& x, const Polygon& p) {
  if (p.n != 3 && p.n != 4) return;
  {
    Vec3 c = p.v[0] + p.v[1] + p.v[2];
    if (p.n == 4) c += p.v[3];
    fallbackDir_ = safeNormalize(c / double(p.n) - x, Vec3(0, 0, 1));  // only used when invalid
  }
  if (!inFrontOf(x, p)) return;
  if (p.n == 4 && SphericalRectangle::isRectangle(p)) {
    rect_ = SphericalRectangle(x, p.v[0], p.v[1] - p.v[0], p.v[3] - p.v[0]);
    if (rect_.valid() && rect_.solidAngle() >= SphericalRectangle::kAccurateSolidAngle) {
      useRect_ = true;
      omega_ = rect_.solidAngle();
      valid_ = true;
      return;
    }
  }
  // A quad is split along the diagonal whose end points are the less nearly opposite as seen
  // from x: a diagonal passing close to x is an artificial edge near which the triangles' solid
  // angles are ill-conditioned (Van Oosterom-Strackee's denominator vanishes as 1 + A.C -> 0).
  int k = 0;  // triangles (v_k, v_k+1, v_k+2) and (v_k, v_k+2, v_k+3)
  if (p.n == 4) {
    Vec3 d[4];
    for (int i = 0; i < 4; ++i) d[i] = safeNormalize(p.v[i] - x, Vec3(0.0));
    if (glm::dot(d[1], d[3]) > glm::dot(d[0], d[2])) k = 1;
  }
  auto V = [&](int i) -> const Vec3& { return p.v[(k + i) % p.n]; };
  tri_[0] = SphericalTriangle(x, V(0), V(1), V(2));
  double o0 = tri_[0].valid() ? tri_[0].solidAngle() : 0.0, o1 = 0.0;
  if (p.n == 4) {
    tri_[1] = SphericalTriangle(x, V(0), V(2), V(3));
    o1 = tri_[1].valid() ? tri_[1].solidAngle() : 0.0;
  }
  omega_ = o0 + o1;
  if (!(omega_ > 0.0) || !std::isfinite(omega_)) {
    // Too small to sample: report the solid angle, but stay invalid.
    omega_ = triangleSolidAngle(x, V(0), V(1), V(2)) + (p.n == 4 ? triangleSolidAngle(x, V(0), V(2), V(3)) : 0.0);
    return;
  }
  p0_ = o0 / omega_;
  valid_ = true;
}

Vec3 SolidAngleSampler::sample(double u1, double u2) const {
  if (!valid_) return fallbackDir_;
  if (useRect_) return rect_.sample(u1, u2);
  u1 = clampU(u1);
  if (u1 < p0_) return tri_[0].sample(std::min(u1 / p0_, kOneMinusEpsilon), u2);
  return tri_[1].sample(std::min((u1 - p0_) / (1.0 - p0_), kOneMinusEpsilon), u2);
}

// =============================================================================================
// AliasTable
// =============================================================================================

AliasTable::AliasTable(const std::vector<double>& weights) {
  const size_t n = weights.size();
  if (n > static_cast<size_t>(std::numeric_limits<int>::max()))
    throw Error("AliasTable: too many weights", ErrorKind::Internal);
  double wmax = 0.0;
  for (size_t i = 0; i < n; ++i) {
    double w = weights[i];
    if (!std::isfinite(w) || w < 0.0)
      throw Error("AliasTable: weight " + std::to_string(i) +
                                  " is negative or not finite", ErrorKind::Internal);
    wmax = std::max(wmax, w);
  }
  pmf_.assign(n, 0.0);
  if (n == 0 || wmax == 0.0) return;  // empty
  // Sum of the weights rescaled by their maximum (no overflow), with Neumaier compensation.
  double sum = 0.0, comp = 0.0;
  for (double w : weights) {
    double v = w / wmax, t = sum + v;
    comp += std::fabs(sum) >= v ? (sum - t) + v : (v - t) + sum;
    sum = t;
  }
  sum += comp;
  total_ = sum * wmax;
  for (size_t i = 0; i < n; ++i) pmf_[i] = (weights[i] / wmax) / sum;

  // Vose 1991: scaled probabilities q_i = n p_i; pair each q < 1 ("small") with a q >= 1
  // ("large") that donates the rest of the small one's bin.
  prob_.assign(n, 1.0);
  alias_.resize(n);
  std::vector<double> q(n);
  std::vector<int> small, large;
  small.reserve(n);
  large.reserve(n);
  for (size_t i = 0; i < n; ++i) {
    q[i] = pmf_[i] * static_cast<double>(n);
    alias_[i] = static_cast<int>(i);
    (q[i] < 1.0 ? small : large).push_back(static_cast<int>(i));
  }
  while (!small.empty() && !large.empty()) {
    int s = small.back();
    small.pop_back();
    int l = large.back();
    prob_[s] = q[s];
    alias_[s] = l;
    q[l] = (q[l] + q[s]) - 1.0;
    if (q[l] < 1.0) {
      large.pop_back();
      small.push_back(l);
    }
  }
  // Leftovers have q = 1 up to rounding: they keep their own bin. A zero-weight leftover (not
  // reachable for any realistic n, but never allowed to be sampled) is sent to the largest
  // weight instead.
  int imax = static_cast<int>(std::max_element(pmf_.begin(), pmf_.end()) - pmf_.begin());
  for (int i : large) prob_[i] = 1.0;
  for (int i : small) {
    if (pmf_[i] > 0.0) {
      prob_[i] = 1.0;
    } else {
      prob_[i] = 0.0;
      alias_[i] = imax;
    }
  }
}

int AliasTable::sample(double u, double* pmfOut, double* uRemapped) const {
  if (empty()) {
    if (pmfOut) *pmfOut = 0.0;
    if (uRemapped) *uRemapped = clampU(u);
    return -1;
  }
  const int n = size();
  double scaled = clampU(u) * n;
  int i = std::min(static_cast<int>(scaled), n - 1);
  double f = scaled - i;  // uniform in [0,1), independent of i
  int result;
  double ur;
  if (f < prob_[i]) {
    result = i;
    ur = f / prob_[i];
  } else {
    result = alias_[i];
    ur = (f - prob_[i]) / (1.0 - prob_[i]);
  }
  if (pmfOut) *pmfOut = pmf_[result];
  if (uRemapped) *uRemapped = std::min(std::max(ur, 0.0), kOneMinusEpsilon);
  return result;
}


// =============================================================================================
// CosineBoxSampler (method C)
// =============================================================================================

CosineBoxSampler::CosineBoxSampler(const Vec3& x, const Vec3& n, const Polygon& j) : x_(x), j_(j) {
  if (j.n != 3 && j.n != 4) return;
  double nl = glm::length(n);
  if (!(nl > 0.0) || !std::isfinite(nl)) return;
  n_ = n / nl;
  makeFrame(n_, t_, b_);
  if (!inFrontOf(x, j)) return;

  // Planes through x and each edge, oriented so that the direction to the centroid is inside.
  Vec3 toC = j.centroid() - x;
  double orient = 0.0;
  for (int i = 0; i < j.n; ++i) {
    edgeN_[i] = glm::cross(j.v[i] - x, j.v[(i + 1) % j.n] - j.v[i]);
    orient += glm::dot(edgeN_[i], toC);
  }
  if (!(orient != 0.0) || !std::isfinite(orient)) return;
  if (orient < 0.0)
    for (int i = 0; i < j.n; ++i) edgeN_[i] = -edgeN_[i];

  Vec3 L[8];
  const int m = clipToUpperHalfSpace(x, t_, b_, n_, j, L);
  if (m < 3) return;

  // theta range, in sin^2(theta).
  double smin = 1.0, smax = 0.0;
  bool pole = false;
  for (int k = 0; k < m; ++k) {
    const Vec3& P = L[k];
    double rxy2 = P.x * P.x + P.y * P.y, r2 = rxy2 + P.z * P.z;
    if (!(r2 > 0.0)) return;  // a vertex at x: x is not strictly in front
    double s = rxy2 / r2;
    smin = std::min(smin, s);
    smax = std::max(smax, s);
    if (rxy2 == 0.0) pole = true;  // a vertex on the pole
  }
  // phi: signed azimuth steps along the contour; interior closest approach of each arc. Cross
  // products as P x (Q - P), see above.
  double psi = 0.0, psiMin = 0.0, psiMax = 0.0;
  for (int k = 0; k < m; ++k) {
    const Vec3& P = L[k];
    const Vec3& Q = L[(k + 1) % m];
    const Vec3 E = Q - P;
    double cr = P.x * E.y - P.y * E.x, dt = P.x * Q.x + P.y * Q.y;
    if (cr == 0.0 && dt < 0.0) pole = true;  // the arc runs through the pole
    psi += std::atan2(cr, dt);
    psiMin = std::min(psiMin, psi);
    psiMax = std::max(psiMax, psi);
    // Along the great circle of normal mm, z has a single maximum, at sin^2(theta) = mm_z^2/|mm|^2;
    // it lies inside the arc iff z increases leaving P towards Q ((mm x P).z > 0) and decreases
    // arriving at Q ((mm x Q).z < 0). A minimum of z cannot lie inside an arc of the upper
    // hemisphere, so the largest theta is at a vertex.
    Vec3 mm = glm::cross(P, E);
    double ml2 = glm::dot(mm, mm);
    if (ml2 > 0.0) {
      double dzP = mm.x * P.y - mm.y * P.x;
      double dzQ = mm.x * Q.y - mm.y * Q.x;
      if (dzP > 0.0 && dzQ < 0.0) smin = std::min(smin, mm.z * mm.z / ml2);
    }
  }
  // Winding 2pi: the pole is inside. Closest approach below 1e-10 rad: treat it as inside too
  // (conservative: the box only grows, by a negligible projected solid angle).
  if (std::fabs(psi) > kPi || smin < 1e-20) pole = true;
  poleInside_ = pole;
  if (pole) {
    phi1_ = 0.0;
    phi2_ = kTwoPi;
    s1_ = 0.0;
  } else {
    double phi0 = std::atan2(L[0].y, L[0].x);
    double margin = 1e-12 + 1e-9 * (psiMax - psiMin);
    phi1_ = phi0 + psiMin - margin;
    phi2_ = phi0 + psiMax + margin;
    s1_ = smin * (1.0 - 1e-9);
  }
  s2_ = std::min(1.0, smax + (1.0 - smax) * 1e-9);
  boxPSA_ = 0.5 * (phi2_ - phi1_) * (s2_ - s1_);
  valid_ = boxPSA_ > 0.0 && std::isfinite(boxPSA_);
}

Vec3 CosineBoxSampler::sample(double u1, double u2) const {
  if (!valid_) return n_;
  u1 = clampU(u1);
  u2 = clampU(u2);
  double phi = phi1_ + u1 * (phi2_ - phi1_);
  double ds = s2_ - s1_;
  double sinTheta = safeSqrt(s1_ + u2 * ds);
  double cosTheta = safeSqrt((1.0 - s1_) - u2 * ds);
  return (sinTheta * std::cos(phi)) * t_ + (sinTheta * std::sin(phi)) * b_ + cosTheta * n_;
}

double CosineBoxSampler::pdf(const Vec3& dir) const {
  if (!valid_) return 0.0;
  double lx = glm::dot(dir, t_), ly = glm::dot(dir, b_), lz = glm::dot(dir, n_);
  if (!(lz > 0.0)) return 0.0;
  double rxy2 = lx * lx + ly * ly, r2 = rxy2 + lz * lz;
  double s = rxy2 / r2;
  if (s < s1_ || s > s2_) return 0.0;
  if (!poleInside_) {
    double d = std::atan2(ly, lx) - phi1_;
    d -= kTwoPi * std::floor(d / kTwoPi);
    if (d > phi2_ - phi1_) return 0.0;
  }
  return (lz / std::sqrt(r2)) / boxPSA_;
}

bool CosineBoxSampler::hitsPolygon(const Vec3& dir) const {
  if (!valid_) return false;
  for (int i = 0; i < j_.n; ++i)
    if (glm::dot(edgeN_[i], dir) < 0.0) return false;
  return true;
}

Vec3 CosineBoxSampler::sampleRejection(Rng& rng, int maxTries, bool* accepted) const {
  bool ok = false;
  Vec3 d = n_;
  if (valid_) {
    for (int i = 0; i < maxTries; ++i) {
      double u1 = rng.uniform();
      double u2 = rng.uniform();
      d = sample(u1, u2);
      if (hitsPolygon(d)) {
        ok = true;
        break;
      }
    }
  }
  if (accepted) *accepted = ok;
  return d;
}

double CosineBoxSampler::polygonProjectedSolidAngle() const {
  return valid_ ? projectedSolidAngle(x_, n_, j_) : 0.0;
}

double CosineBoxSampler::acceptanceProbability() const {
  return valid_ ? polygonProjectedSolidAngle() / boxPSA_ : 0.0;
}

} // namespace rg
