#pragma once
// Solid angles of the RadGather Core, geometry only: of a triangle (Van Oosterom & Strackee) and
// projected, of a polygon (Lambert's contour formula with horizon clipping), which is pi times
// the point-to-polygon form factor. The form factors and method D use them without the samplers.
#include "geometry/Geometry.h"

#include <cmath>

namespace rg {

/// Solid angle subtended at x by the triangle abc, in [0, 2pi], by Van Oosterom & Strackee
/// (1983): tan(Omega/2) = |det(A,B,C)| / (|A||B||C| + (A.B)|C| + (A.C)|B| + (B.C)|A|),
/// A = a - x etc., evaluated with atan2 and with the determinant formed from edge vectors
/// (a - x).((b - a) x (c - a)), which stays accurate for small or distant triangles.
/// Returns 0 for degenerate input or x in the triangle's plane; never NaN for finite input.
double triangleSolidAngle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);

/// triangleSolidAngle in the scalar type S, on points given in S: the library uses double
/// (S = double is triangleSolidAngle itself). The float version exists so that a test can show
/// what float would cost: a triangle of size a at distance r keeps a relative accuracy ~eps r/a,
/// 6e-4 in float at r/a = 1e4, where double keeps 1e-12.
template <class S>
S triangleSolidAngleIn(const glm::vec<3, S>& x, const glm::vec<3, S>& a, const glm::vec<3, S>& b,
                       const glm::vec<3, S>& c) {
  const glm::vec<3, S> ra = a - x, rb = b - x, rc = c - x;
  const S la = glm::length(ra), lb = glm::length(rb), lc = glm::length(rc);
  if (!(la > S(0) && lb > S(0) && lc > S(0))) return S(0);
  // det(ra, rb, rc) = ra . ((b - a) x (c - a)): the edge vectors carry the triangle's size
  // exactly, where ra x rb of two long, nearly parallel vectors would cancel.
  const S det = glm::dot(ra, glm::cross(b - a, c - a));
  if (det == S(0)) return S(0);
  const S den = la * lb * lc + glm::dot(ra, rb) * lc + glm::dot(ra, rc) * lb + glm::dot(rb, rc) * la;
  const S omega = S(2) * std::atan2(std::fabs(det), den);
  return std::isfinite(omega) ? omega : S(0);
}

/// The angle between two vectors from the length of their cross product s >= 0 and their dot
/// product c: atan2(s, c) in [0, pi], within 2 ulp of std::atan2 (Geometry.EdgeAngle*), without
/// its special cases. Lambert's contour sum takes one per edge, and glibc's atan2 was a fifth of
/// a big solve's time. The branch (s against |c|, the sign of c) leaves atan t, t in [0, 1]; past
/// 1/2, atan t = pi/4 + atan((t - 1)/(t + 1)); on |t| <= 1/2, atan t = t + t^3 R(t^2), R a
/// degree-11 Chebyshev fit on [0, 1/4] (mpmath, 50 digits; error 7e-17, under the rounding).
/// NaN in gives NaN out; s = c = 0 gives 0.
inline double edgeAngle(double s, double c) {
  const double a = std::fabs(c);
  const bool steep = s > a;  // past pi/4: atan2 = pi/2 - atan(a/s)
  const double num = steep ? a : s, den = steep ? s : a;
  // Reduced to t in [0, 1/2]; above that t -> (t - 1)/(t + 1), formed from num and den, whose
  // difference is then exact (Sterbenz), and p = pi/4 + atan of it.
  const bool shift = 2 * num > den;
  const double t = shift ? (num - den) / (num + den) : den != 0 ? num / den : num;  // (den = 0: s = c = 0)
  const double z = t * t;
  // R by Estrin's scheme (a chain of four multiply-adds instead of Horner's eleven).
  const double z2 = z * z, z4 = z2 * z2, z8 = z4 * z4;
  const double r01 = -0.33333333333333326 + 0.199999999999916 * z, r23 = -0.14285714284106285 + 0.11111110990139533 * z;
  const double r45 = -0.09090904370311348 + 0.07692198451257941 * z, r67 = -0.06665052856794013 + 0.058664967492257074 * z;
  const double r89 = -0.05157516225552972 + 0.04283578705573422 * z, rab = -0.02895352123252625 + 0.011152908092096216 * z;
  const double r = (r01 + r23 * z2) + (r45 + r67 * z2) * z4 + (r89 + rab * z2) * z8;
  const double p = t + t * z * r;  // atan t
  // The angle is k pi/4 +- p (k from the branch), with k pi/4 as a double and its remainder.
  static constexpr double hi[5] = {0, 0.7853981633974483, 1.5707963267948966, 2.356194490192345, 3.141592653589793};
  static constexpr double lo[5] = {0, 3.061616997868383e-17, 6.123233995736766e-17, 9.184850993605148e-17,
                                   1.2246467991473532e-16};
  // s <= |c|: k = shift, +p; steep: k = 2 - shift, -p; c < 0 mirrors: k -> 4 - k, p -> -p.
  int k = steep ? 2 - int(shift) : int(shift);
  bool plus = !steep;
  if (c < 0) { k = 4 - k; plus = !plus; }
  return hi[k] + ((plus ? p : -p) + lo[k]);
}

/// Projected solid angle of polygon p seen from x with unit normal n: the integral over p's
/// solid angle of max(cos(theta_x), 0), which equals pi * F(dA_x -> p) for unoccluded p.
/// Lambert's contour formula (1760): (1/2) * sum_k gamma_k (n . c_k) over the edges of p
/// clipped to the half-space in front of x's tangent plane (gamma_k the angle the edge subtends at
/// x, c_k the unit normal of the plane through x and the edge). Returns 0 if x is behind or in
/// p's plane, if p lies entirely below x's horizon, or for a degenerate p. Result in [0, pi].
/// Each term is formed from atan2(|P x Q|, P.Q) and (n.(P x Q))/|P x Q| with P x Q evaluated as
/// P x (Q - P): tiny edges and x very close to p are harmless, and a polygon of size a at
/// distance r keeps a relative accuracy ~eps r/a (not eps (r/a)^2).
double projectedSolidAngle(const Vec3& x, const Vec3& n, const Polygon& p);
/// Point-to-polygon form factor F(dA_x -> p) = projectedSolidAngle / pi (unoccluded).
double pointToPolygonFormFactor(const Vec3& x, const Vec3& n, const Polygon& p);

/// Is x strictly on the front (normal) side of p's plane? Also false for degenerate polygons.
bool inFrontOf(const Vec3& x, const Polygon& p);

/// What inFrontOf computes of p (its unit normal and vertex average; valid: a triangle or quad
/// with a normal), for many points against one polygon; the answers are the same numbers.
struct FrontTest {
  explicit FrontTest(const Polygon& p);
  bool operator()(const Vec3& x) const { return valid && glm::dot(x - centre, normal) > 0.0; }
  Vec3 normal{0.0}, centre{0.0};
  bool valid = false;
};
/// projectedSolidAngle(x, n, p) with p's FrontTest prepared.
double projectedSolidAngle(const Vec3& x, const Vec3& n, const Polygon& p, const FrontTest& front);

/// Vertices of p relative to x, expressed in the frame (t, b, n) of x, clipped to the half-space
/// z >= 0 in front of x's tangent plane (Sutherland & Hodgman 1974). A convex polygon of n
/// vertices gives a convex polygon of at most n+1 vertices. Crossing points get z = 0 exactly.
/// Returns the vertex count (0 when p lies entirely below the horizon).
int clipToUpperHalfSpace(const Vec3& x, const Vec3& t, const Vec3& b, const Vec3& n, const Polygon& p, Vec3 out[8]);

} // namespace rg
