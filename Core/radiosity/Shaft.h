#pragma once
// Conservative full-visibility test for a pair of convex polygons (shaft culling, after Haines
// and Wallace 1991): the pair is certainly unoccluded if no other patch meets the convex hull of
// their vertices. The hull is built exactly from its supporting planes; a patch is cleared only
// when a separating plane is found among the hull's faces and the patch's own plane, so the test
// may call a free shaft blocked (never the reverse).
//
// The patches sit in a bounding-box hierarchy: a node whose box misses the hull's box, or lies
// wholly outside one of the hull's planes, is skipped with all its patches (each of them would be
// cleared by that plane), so a test costs about the log of the scene plus the patches near the
// shaft, and its answer is that of testing every patch.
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
  struct Node {
    Bounds box;
    int first = 0, count = 0;  ///< leaf: order_[first .. first + count); inner: count = 0
    int right = -1;            ///< inner: the second child (the first is the next node)
  };
  int build(std::vector<Vec3>& centre, int first, int count);
  /// Whether patch q meets the hull of P[0..n) with supporting planes pl[0..np).
  bool meets(size_t q, const Vec3* P, int n, const Vec3* pn, const double* pd, int np) const;

  std::vector<Polygon> patches_;
  std::vector<Bounds> boxes_;
  std::vector<Vec3> normals_;
  std::vector<Node> nodes_;
  std::vector<int> order_;
  double tol_ = 0;
};

} // namespace rg
