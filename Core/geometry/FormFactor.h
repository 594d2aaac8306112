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

/// A source polygon prepared for many receivers: its front test and a sphere about the front
/// test's centre (the vertex average) that holds it.
struct PreparedSource {
  explicit PreparedSource(const Polygon& p);
  const Polygon* poly;
  FrontTest front;
  double radius = 0;
};

/// One receiver's form factors to many sources: formFactorPolygonPolygon(receiver, source,
/// nearFieldOrder(receiver, source, order)), the same numbers, with the receiver's two rules,
/// centroid, radius and normal prepared once.
///
/// For many sources at once (the closure correction, radiosity/Closure.cpp) the receiver can
/// also take a lower rule for all of its sources that are not near, chosen from the nearest of
/// them: a rule's error over a receiver of radius r, from a source at distance d, falls as a
/// power of r/d, so far from every source fewer points do. One rule for all of a
/// receiver's sources keeps their sum what it must be: in a closed scene the point form
/// factors sum to 1 at every point, so any single rule's sum is 1 (a closed furnace stays exact).
/// The tiers, with the largest relative error of one pair's form factor against an order-8
/// rule over 4,000 random pairs at the tier's nearest ratio (receivers of either shape, sources
/// of 0.2-20 radii, any orientation): the base rule (3) at 2 radii 1.7e-3 (the near rule takes
/// over below), order 2 from 8 radii 6.2e-4, the centroid from 64 radii 3.4e-4
/// (FormFactor.ReceiverTiersAreAccurateFromTheirRatio).
class ReceiverFormFactors {
public:
  enum class Tier : uint8_t { Base = 0, Mid = 1, Far = 2 };
  static constexpr double kNearRatio = 2, kMidRatio = 8, kFarRatio = 64;
  ReceiverFormFactors(const Polygon& receiver, int order);
  double to(const Polygon& source) const { return to(source, ratio(source), Tier::Base); }
  /// The distance from the receiver's centroid to source, in receiver radii.
  double ratio(const Polygon& source) const;
  /// The same, or a lower bound of it when that is already kFarRatio or more (from the
  /// source's sphere: the tier and the near test come out the same).
  double ratio(const PreparedSource& source) const;
  /// The tier for a receiver whose nearest source that is not near (ratio >= kNearRatio) is
  /// at `nearest` radii.
  static Tier tierFor(double nearest) {
    return nearest >= kFarRatio ? Tier::Far : nearest >= kMidRatio ? Tier::Mid : Tier::Base;
  }
  /// F(receiver -> source), source at `ratio` radii: the near rule below kNearRatio, else the
  /// tier's (never above the base order).
  double to(const Polygon& source, double ratio, Tier tier) const { return to(PreparedSource(source), ratio, tier); }
  double to(const PreparedSource& source, double ratio, Tier tier) const;

private:
  std::vector<QuadPoint> base_, near_, mid_;
  Vec3 centroid_, normal_;
  double radius_ = 0;
};

/// Can any point of b be seen from the front of a's plane and vice versa (a cheap,
/// conservative test on the vertices)?
bool mayFaceEachOther(const Polygon& a, const Vec3& na, const Polygon& b, const Vec3& nb);

} // namespace rg
