#pragma once
// Form factors in double precision.
//  - point to polygon: Lambert's contour formula, exact for a fully visible polygon, after
//    clipping the polygon to the half-space in front of the receiving point;
//  - polygon to polygon: Gauss-Legendre quadrature of the point form factor over the receiver.
#include "geometry/Geometry.h"
#include "geometry/SolidAngle.h"
#include <vector>

namespace rg {

/// F(dA_x -> P) = (1/pi) * integral over P of cos(theta_x) cos(theta_y) / r^2 dA, unoccluded.
/// One-sided: 0 if x is behind P's plane; the part of P behind x's tangent plane is clipped.
double formFactorPointPolygon(const Vec3& x, const Vec3& nx, const Polygon& p);
/// The same with p's front test prepared (geometry/SolidAngle.h), for many points against one p.
double formFactorPointPolygon(const Vec3& x, const Vec3& nx, const Polygon& p, const FrontTest& front);

/// Quadrature point on a polygon with its weight (the weights sum to the polygon's area).
struct QuadPoint { Vec3 p; double w; };
/// Tensor Gauss-Legendre rule with `order` points per dimension (order in 1..8): bilinear
/// map for quads, Duffy's collapsed square for triangles.
void gaussPoints(const Polygon& p, int order, std::vector<QuadPoint>& out);

/// F(A_r -> A_s) = (1/A_r) integral over A_r of F(dA_x -> A_s) dA_x, unoccluded.
double formFactorPolygonPolygon(const Polygon& receiver, const Polygon& source, int order);
/// The same, also returning the smallest and largest point form factor over the quadrature
/// points: their spread estimates how much the irradiance from source varies over receiver.
double formFactorPolygonPolygon(const Polygon& receiver, const Polygon& source, int order,
                                double& fmin, double& fmax);

/// The Gauss order to use for F(receiver -> source): `order`, raised by 3 (at most 8) when the
/// receiver's centroid lies within twice the receiver's radius of the source. There the point
/// form factor varies sharply over the receiver (logarithmically along a shared edge, steeply
/// beside a thin source), and a low-order rule misses it: a wall leaf under a ceiling strip
/// 1e-3 wide gets a form factor some percent off, and the closure correction, which compares
/// the leaf's own form factors with its ancestors', turns that into lost power
/// (RadiosityStability.GrazingEmitter: 1.1% of the balance at order 3 and eps 5e-5).
int nearFieldOrder(const Polygon& receiver, const Polygon& source, int order);

/// One receiver's form factors to many sources: formFactorPolygonPolygon(receiver, source,
/// nearFieldOrder(receiver, source, order)), the same numbers, with the receiver's two rules,
/// centroid, radius and normal prepared once.
class ReceiverFormFactors {
public:
  ReceiverFormFactors(const Polygon& receiver, int order);
  double to(const Polygon& source) const;

private:
  std::vector<QuadPoint> base_, near_;
  Vec3 centroid_, normal_;
  double radius_ = 0;
};

/// Can any point of b be seen from the front of a's plane and vice versa (a cheap,
/// conservative test on the vertices)?
bool mayFaceEachOther(const Polygon& a, const Vec3& na, const Polygon& b, const Vec3& nb);

} // namespace rg
