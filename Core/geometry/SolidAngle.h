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
