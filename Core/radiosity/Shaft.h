#pragma once
// Conservative full-visibility test for a pair of convex polygons (shaft culling, after Haines
// and Wallace 1991): the pair is certainly unoccluded if no other patch meets the convex hull of
// their vertices. The hull is built exactly from its supporting planes; a patch is cleared only
// when a separating plane is found among the hull's faces and the patch's own plane, so the test
// may call a free shaft blocked (never the reverse).
#include "geometry/Geometry.h"
#include <vector>

namespace rg {

class ShaftTester {
public:
  /// `patches`: every patch of the scene; patch i has index i.
  explicit ShaftTester(const std::vector<Polygon>& patches);
  /// True if nothing but patches pa and pb can meet the hull of polygons a and b.
  bool clear(const Polygon& a, int pa, const Polygon& b, int pb) const;

private:
  std::vector<Polygon> patches_;
  std::vector<Bounds> boxes_;
  std::vector<Vec3> normals_;
  double tol_ = 0;
};

} // namespace rg
