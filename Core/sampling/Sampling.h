#pragma once
// Sampling library of the RadGather Core: the sampling routines the per-pixel Monte Carlo final
// gather (Bekaert, Dutre, Willems 1996) is built from. The random numbers (Rng, hashCombine) are
// in sampling/Random.h, the solid angles and Lambert's formula in geometry/SolidAngle.h; both are
// included here.
//
//  - cosine hemisphere    Malley's method on Shirley-Chiu's concentric disk (stratification
//                         preserving).
//  - SphericalTriangle    uniform sampling of the solid angle of a triangle (Arvo 1995),
//                         rewritten so that no step cancels catastrophically for small triangles.
//  - SphericalRectangle   uniform sampling of the solid angle of a rectangle (Urena, Fajardo,
//                         King 2013).
//  - SolidAngleSampler    method B of the paper for a triangle or a convex quad.
//  - CosineBoxSampler     method C of the paper: cosine-weighted sampling of a (theta,phi) box
//                         bounding the polygon, with the hit test and the rejection variant.
//  - AliasTable           Vose's alias method (choosing the term j in O(1), paper eq. 7).
//
// Conventions: all directions are unit vectors leaving the point x; solid angles in steradians;
// all pdfs are with respect to solid angle unless said otherwise. Everything is double precision.
// Random inputs u are in [0,1); samplers accept u == 1 too (clamped) but never produce NaN.
#include "geometry/Geometry.h"
#include "geometry/SolidAngle.h"
#include "sampling/Random.h"
#include <cstdint>
#include <vector>

namespace rg {

// ---------------------------------------------------------------------------------------------
// Cosine-weighted hemisphere
// ---------------------------------------------------------------------------------------------

/// Cosine-weighted direction in the local frame (z up): pdf cos(theta)/pi. Concentric disk
/// mapping (Shirley & Chiu 1997) lifted to the hemisphere (Malley's method), so stratified
/// (u1,u2) give stratified directions.
Vec3 sampleCosineHemisphere(double u1, double u2);
/// pdf of sampleCosineHemisphere with respect to solid angle: max(cosTheta,0)/pi.
double cosineHemispherePdf(double cosTheta);

// ---------------------------------------------------------------------------------------------
// Spherical triangles
// ---------------------------------------------------------------------------------------------

/// Uniform sampling of the solid angle subtended at x by the triangle abc (Arvo 1995,
/// "Stratified sampling of spherical triangles", SIGGRAPH). Arvo's two steps are kept: u1 picks
/// the sub-triangle (A, B, C') of area u1*Omega with C' on the arc AC, u2 picks the point on the
/// arc B C' uniformly in cosine. The closed form for C' is rewritten (see Sampling.cpp) so that
/// the arc length AC' comes from an atan2 with no cancelling difference, and every "1 - cos" is
/// computed as a squared chord: the distribution holds for tiny triangles (tested by chi-square
/// at 1e-15 sr; at 1e-19 sr the samples still land on the triangle).
/// Vertex order does not matter. valid() is false (solidAngle() ~ 0, or x in the plane, or a
/// degenerate triangle): then sample() returns the direction to the centroid (or +z) and pdf() 0.
class SphericalTriangle {
public:
  /// Below this solid angle the triangle is reported invalid (the caller should use area
  /// sampling or drop the term: its contribution is negligible).
  static constexpr double kMinSolidAngle = 1e-20;

  SphericalTriangle() = default;
  SphericalTriangle(const Vec3& x, const Vec3& a, const Vec3& b, const Vec3& c);
  bool valid() const { return valid_; }
  double solidAngle() const { return omega_; }
  double pdf() const { return valid_ ? 1.0 / omega_ : 0.0; }
  /// Unit direction from x, uniform in the triangle's solid angle.
  Vec3 sample(double u1, double u2) const;

private:
  bool valid_ = false;
  double omega_ = 0;
  Vec3 A_{0, 0, 1}, B_{0, 0, 1};  // unit directions to the first two vertices
  Vec3 AminusB_{0.0};             // A - B
  Vec3 eAC_{0.0};                 // unit tangent at A along the arc towards C
  double sinAlpha_ = 0, cosAlpha_ = 1, alpha_ = 0;  // interior angle at A
  double sinC_ = 0, sin2HalfC_ = 0;                 // arc AB: sin c and sin^2(c/2)
  double arcB_ = 0;                                 // arc AC
};

// ---------------------------------------------------------------------------------------------
// Solid angle of a rectangle
// ---------------------------------------------------------------------------------------------

/// Uniform sampling of the solid angle subtended at x by a rectangle (Urena, Fajardo, King
/// 2013, "An area-preserving parametrization for spherical rectangles", EGSR): u1 chooses the
/// abscissa xu so that the strip [x0,xu] holds the fraction u1 of the solid angle, u2 chooses the
/// ordinate uniformly in the sine of the elevation along that strip. Corner angles come in closed
/// form (atan2); the total solid angle from the corner closed form when x's foot is inside the
/// rectangle, else from two Van Oosterom-Strackee triangles; 1 - h^2 is formed without
/// cancellation, and so are Urena's N = b0 cos(au) + b1 and G(x0) when the rectangle lies far
/// along edge1 (seen nearly edge-on). What remains is inherent to the closed form: the abscissa
/// is found from gamma = G(x0) + u1*Omega, G the signed solid angle of the strip between x's foot
/// and the rectangle along edge0, so its relative accuracy is ~eps*|G|/Omega, poor for tiny
/// rectangles far off-axis along edge0; SolidAngleSampler switches to two spherical triangles
/// below kAccurateSolidAngle (there eps*pi/1e-6 ~ 3e-10).
class SphericalRectangle {
public:
  static constexpr double kMinSolidAngle = 1e-20;
  /// Below this solid angle SolidAngleSampler prefers two SphericalTriangles.
  static constexpr double kAccurateSolidAngle = 1e-6;

  SphericalRectangle() = default;
  /// Rectangle {corner + s*edge0 + t*edge1, s,t in [0,1]}; edge0 and edge1 orthogonal (edge1 is
  /// made exactly orthogonal to edge0 within the plane they span). x may be on either side.
  SphericalRectangle(const Vec3& x, const Vec3& corner, const Vec3& edge0, const Vec3& edge1);
  bool valid() const { return valid_; }
  double solidAngle() const { return S_; }
  double pdf() const { return valid_ ? 1.0 / S_ : 0.0; }
  /// Unit direction from x, uniform in the rectangle's solid angle.
  Vec3 sample(double u1, double u2) const;

  /// True if q has 4 vertices forming a rectangle: v2 = v1 + v3 - v0 and (v1-v0).(v3-v0) = 0,
  /// within relTol relative to the edge lengths.
  static bool isRectangle(const Polygon& q, double relTol = 1e-9);

private:
  bool valid_ = false;
  double S_ = 0;
  Vec3 xAxis_{1, 0, 0}, yAxis_{0, 1, 0};
  Vec3 w_{0, 0, -1};  // offset from x to the rectangle's plane, perpendicular to it
  double x0_ = 0, x1_ = 0, y0_ = 0, y1_ = 0, h_ = 1;  // local coordinates, h = distance to plane
  double G0_ = 0;   // signed solid angle of the strip [0,x0] x [y0,y1] (foot of x at 0)
  double b0_ = 0, bsum_ = 0, n0y2_ = 0;  // Urena's b0, b0 + b1 and (n0.y)^2
};

// ---------------------------------------------------------------------------------------------
// Method B: uniform in the solid angle of a polygon
// ---------------------------------------------------------------------------------------------

/// Uniform sampling of the solid angle subtended at x by a triangle or convex quad (method B of
/// the paper: estimate Omega_j * L_j * vis * cos(theta_x)). A rectangle uses SphericalRectangle;
/// any other quad is split along a diagonal (the one whose end points are less nearly opposite as
/// seen from x) into two SphericalTriangles, chosen in proportion to their solid angles (u1 is
/// remapped, so stratification is kept). Rectangles below SphericalRectangle::kAccurateSolidAngle
/// are sampled as two triangles too. The full solid angle is sampled:
/// if the polygon is partly below x's tangent plane, those directions get cos(theta_x) < 0 and
/// the caller weights them by 0. x must be on the polygon's front (normal) side, else invalid.
/// Invalid also for a degenerate polygon or one whose solid angle is below
/// SphericalTriangle::kMinSolidAngle; then sample() returns the direction to the centroid,
/// pdf() is 0, and solidAngle() reports the (tiny or 0) solid angle.
class SolidAngleSampler {
public:
  SolidAngleSampler() = default;
  SolidAngleSampler(const Vec3& x, const Polygon& p);
  bool valid() const { return valid_; }
  double solidAngle() const { return omega_; }
  double pdf() const { return valid_ ? 1.0 / omega_ : 0.0; }  ///< 1/solidAngle (0 if invalid)
  Vec3 sample(double u1, double u2) const;                     ///< unit direction from x
  bool usesRectangle() const { return useRect_; }

private:
  bool valid_ = false, useRect_ = false;
  double omega_ = 0, p0_ = 1;  // p0_: probability of the first triangle
  SphericalRectangle rect_;
  SphericalTriangle tri_[2];
  Vec3 fallbackDir_{0, 0, 1};
};

// ---------------------------------------------------------------------------------------------
// Choosing a term: Vose's alias method
// ---------------------------------------------------------------------------------------------

/// Discrete distribution over {0..size()-1} with probability proportional to the weights,
/// sampled in O(1) (Walker 1977; construction by Vose 1991, "A linear algorithm for generating
/// random numbers with a given distribution"). Double precision throughout; the weights are
/// rescaled by their maximum first, so huge finite weights do not overflow.
class AliasTable {
public:
  AliasTable() = default;
  /// Weights must be finite and >= 0 (else rg::Error of kind Internal: weights come from the solution, never from the user). No weights, or all zero:
  /// empty() is true (size() still reports the number of weights).
  explicit AliasTable(const std::vector<double>& weights);
  bool empty() const { return total_ <= 0; }
  int size() const { return static_cast<int>(pmf_.size()); }
  /// Index with probability pmf(i); -1 if empty(). *pmf receives pmf(result) (0 if empty).
  /// *uRemapped, if given, receives a fresh uniform number in [0,1) (independent of the choice)
  /// that can be reused for the next sampling decision.
  int sample(double u, double* pmf = nullptr, double* uRemapped = nullptr) const;
  double pmf(int i) const { return (i >= 0 && i < size()) ? pmf_[i] : 0.0; }
  /// Sum of the weights the table was built from (0 if empty).
  double totalWeight() const { return total_; }
  /// The table itself, for callers that pack it with their own data: bin i keeps i with
  /// probability keepProbability(i), else gives aliasOf(i).
  double keepProbability(int i) const { return prob_[i]; }
  int aliasOf(int i) const { return alias_[i]; }

private:
  std::vector<double> pmf_;   // normalised probabilities
  std::vector<double> prob_;  // probability of keeping bin i (else take alias_[i])
  std::vector<int> alias_;
  double total_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Method C: cosine-weighted sampling of a (theta, phi) box
// ---------------------------------------------------------------------------------------------

/// Method C of the paper. In the frame of x (z = n, built with makeFrame) the polygon j is
/// clipped to z >= 0 and its projection on the hemisphere is bounded by the box
/// [theta1,theta2] x [phi1,phi2]:
///  - theta extremes: the largest theta is at a vertex (a great arc inside the upper hemisphere
///    has no interior minimum of z); the smallest is at a vertex or at the arc's closest approach
///    to the pole, found analytically from the arc's plane normal m (sin^2 theta = m_z^2/|m|^2).
///  - phi: azimuth is monotone along an arc not through the pole; the signed azimuth steps
///    atan2(cross_xy, dot_xy) are accumulated around the contour; a winding of 2pi means the pole
///    is inside (then phi spans [0,2pi] and theta1 = 0). The phi range may extend past 2pi or
///    below 0 (it wraps); it is at most pi wide otherwise.
///  - the box is widened by ~1e-9 relative so that rounding can never cut j.
/// Sampling: phi = phi1 + u1 (phi2 - phi1), sin^2 theta = sin^2 theta1 + u2 (sin^2 theta2 -
/// sin^2 theta1); pdf (solid angle) cos(theta) / boxProjectedSolidAngle(), with
/// boxProjectedSolidAngle = (phi2 - phi1)(sin^2 theta2 - sin^2 theta1)/2.
/// Estimator of the paper: L_j * vis * R * boxProjectedSolidAngle(), R = hitsPolygon(dir).
/// x must be in front of j; invalid if not, or if j is entirely below the horizon.
class CosineBoxSampler {
public:
  CosineBoxSampler() = default;
  CosineBoxSampler(const Vec3& x, const Vec3& n, const Polygon& j);
  bool valid() const { return valid_; }
  double boxProjectedSolidAngle() const { return boxPSA_; }
  /// Unit direction from x (world frame) with pdf cos(theta)/boxProjectedSolidAngle().
  Vec3 sample(double u1, double u2) const;
  /// pdf of sample() at dir (unit, world frame): cos(theta)/boxPSA inside the box, else 0.
  double pdf(const Vec3& dir) const;
  /// Does the ray x + t*dir, t > 0, hit the polygon j (boundary included)? Exact sign test of
  /// dir against the planes through x and each edge (x is in front of j, so the cone of j is
  /// pointed and this is the ray/convex polygon test), evaluated in double.
  bool hitsPolygon(const Vec3& dir) const;
  /// Rejection variant: draw box samples until one hits j, at most maxTries times.
  /// *accepted tells whether one did (the last, missing, direction is returned otherwise).
  /// Given acceptance, the direction has pdf cos(theta)/projectedSolidAngle(x,n,j) on the part of
  /// j above the horizon: the per-try acceptance probability is the ratio of PROJECTED solid
  /// angles, projectedSolidAngle(j)/boxProjectedSolidAngle() (see acceptanceProbability()), not a
  /// ratio of solid angles. An accepted sample therefore estimates integral L cos dw over j as
  /// L_j * vis * polygonProjectedSolidAngle(). If no sample is accepted, falling back to an
  /// unbiased estimate of the same term (method A or B) keeps the whole estimator unbiased:
  /// the accepted sample's conditional distribution does not depend on the try count.
  Vec3 sampleRejection(Rng& rng, int maxTries, bool* accepted) const;
  /// projectedSolidAngle(x, n, j), computed on demand (Lambert).
  double polygonProjectedSolidAngle() const;
  /// polygonProjectedSolidAngle() / boxProjectedSolidAngle().
  double acceptanceProbability() const;

  // The box, for inspection: phi in radians (phi1 may be < 0, phi2 may be > 2pi), sin^2 theta.
  double phi1() const { return phi1_; }
  double phi2() const { return phi2_; }
  double sin2Theta1() const { return s1_; }
  double sin2Theta2() const { return s2_; }
  bool poleInside() const { return poleInside_; }
  /// World-frame local axes (t, b, n) of x.
  const Vec3& tangent() const { return t_; }
  const Vec3& bitangent() const { return b_; }
  const Vec3& normal() const { return n_; }

private:
  bool valid_ = false, poleInside_ = false;
  Vec3 x_{0.0}, n_{0, 0, 1}, t_{1, 0, 0}, b_{0, 1, 0};
  Polygon j_;
  std::array<Vec3, 4> edgeN_{};  // (v_i - x) x (v_{i+1} - v_i), oriented so hits are >= 0
  double phi1_ = 0, phi2_ = 0, s1_ = 0, s2_ = 0, boxPSA_ = 0;
};

} // namespace rg
