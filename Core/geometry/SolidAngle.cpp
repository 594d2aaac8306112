// Solid angles (see SolidAngle.h). Moved from the sampling library unchanged.
#include "geometry/SolidAngle.h"

#include <algorithm>
#include <cmath>

namespace rg {

/// Is x strictly on the front (normal) side of p's plane? Also rejects degenerate polygons.
bool inFrontOf(const Vec3& x, const Polygon& p) { return FrontTest(p)(x); }

FrontTest::FrontTest(const Polygon& p) {
  if (p.n != 3 && p.n != 4) return;
  normal = p.normal();
  if (!(glm::dot(normal, normal) > 0.0)) return;
  // Any point of the (planar) polygon will do; the vertex average needs no square roots.
  Vec3 c = p.v[0] + p.v[1] + p.v[2];
  if (p.n == 4) c += p.v[3];
  centre = c / double(p.n);
  valid = true;
}

/// Vertices of p relative to x, expressed in the frame (t, b, n) of x, clipped to the half-space
/// z >= 0 in front of x's tangent plane (Sutherland & Hodgman 1974). A convex polygon of n
/// vertices gives a convex polygon of at most n+1 vertices. Crossing points get z = 0 exactly.
/// Returns the vertex count (0 when p lies entirely below the horizon).
int clipToUpperHalfSpace(const Vec3& x, const Vec3& t, const Vec3& b, const Vec3& n, const Polygon& p, Vec3 out[8]) {
  Vec3 L[4];
  for (int k = 0; k < p.n; ++k) {
    Vec3 r = p.v[k] - x;
    L[k] = Vec3(glm::dot(r, t), glm::dot(r, b), glm::dot(r, n));
  }
  int m = 0;
  for (int k = 0; k < p.n; ++k) {
    const Vec3& P = L[k];
    const Vec3& Q = L[(k + 1) % p.n];
    if (P.z >= 0.0) out[m++] = P;
    if ((P.z > 0.0 && Q.z < 0.0) || (P.z < 0.0 && Q.z > 0.0)) {
      double s = P.z / (P.z - Q.z);
      Vec3 I = P + s * (Q - P);
      I.z = 0.0;
      out[m++] = I;
    }
  }
  return m;
}

// Cross products of two vertex vectors P, Q of a polygon far from x (|P| ~ r, size a << r) are
// formed as P x (Q - P): the products then have the magnitude of the result and the evaluation is
// exact for the rounded vertices, so results keep a relative error ~eps r/a (see Sampling.cpp).

double triangleSolidAngle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c) {
  return triangleSolidAngleIn<double>(x, a, b, c);
}

// =============================================================================================
// Projected solid angle (Lambert)
// =============================================================================================

double projectedSolidAngle(const Vec3& x, const Vec3& n, const Polygon& p) {
  return projectedSolidAngle(x, n, p, FrontTest(p));
}

namespace {
// Lambert's sum over the contour of vertex vectors L[0..m) (relative to x), for unit normal n.
// For a tiny edge gamma_k ~ |P x Q| / (P.Q) and the term stays well defined; an edge of zero
// length contributes nothing.
double lambertSum(const Vec3* L, int m, const Vec3& n) {
  double sum = 0.0;
  for (int k = 0; k < m; ++k) {
    const Vec3& P = L[k];
    const Vec3& Q = L[k + 1 < m ? k + 1 : 0];
    const Vec3 c = glm::cross(P, Q - P);  // = P x Q, see above
    const double s = glm::length(c);
    if (!(s > 0.0)) continue;
    sum += edgeAngle(s, glm::dot(P, Q)) * (glm::dot(c, n) / s);
  }
  return sum;
}
}  // namespace

double projectedSolidAngle(const Vec3& x, const Vec3& n, const Polygon& p, const FrontTest& front) {
  if (!front(x)) return 0.0;
  double nl = glm::length(n);
  if (!(nl > 0.0) || !std::isfinite(nl)) return 0.0;
  const Vec3 nz = n / nl;
  // Lambert: (1/2) sum_k gamma_k (n . c_k), gamma_k = angle(P,Q), c_k = (P x Q)/|P x Q|. When no
  // vertex is below x's tangent plane (the common case) nothing is clipped and the sum is taken
  // on the vertex vectors as they are; else on the polygon clipped in x's frame, where n is z.
  Vec3 L[8];
  bool below = false;
  for (int k = 0; k < p.n; ++k) {
    L[k] = p.v[size_t(k)] - x;
    below |= glm::dot(L[k], nz) < 0.0;
  }
  double sum;
  if (!below) {
    sum = lambertSum(L, p.n, nz);
  } else {
    Vec3 t, b;
    makeFrame(nz, t, b);
    const int m = clipToUpperHalfSpace(x, t, b, nz, p, L);
    if (m < 3) return 0.0;
    sum = lambertSum(L, m, Vec3(0, 0, 1));
  }
  // The polygon (clipped or not) is convex and seen from its front, so all of its contour winds
  // the same way: |sum| is the projected solid angle whatever the orientation of the frame.
  double psa = 0.5 * std::fabs(sum);
  if (!std::isfinite(psa)) return 0.0;
  return std::min(psa, kPi);
}

double pointToPolygonFormFactor(const Vec3& x, const Vec3& n, const Polygon& p) {
  return projectedSolidAngle(x, n, p) / kPi;
}

} // namespace rg
