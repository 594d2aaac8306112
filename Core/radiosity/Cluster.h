#pragma once
// A cluster hierarchy over a mesh's patches, for hierarchical radiosity with clustering (Smits,
// Arvo and Greenberg 1994; Sillion 1995): a binary bounding-volume hierarchy built by median
// splits of the patch centroids along the longest axis. Each cluster holds a contiguous range
// of a patch order, so a point can be drawn on a cluster in proportion to area in O(log n).
//
// Either end of a link may be a cluster (Link::source or Link::receiver = clusterRef(c)). A
// cluster source carries its radiance seen from the receiver with the transport
// sum_j F(receiver -> patch j) vis of all its patches; a cluster receiver gathers the area average
// over its patches and spreads it to them (RadiositySolution::gatherClusterReceivers). The form
// factors are estimated by Monte Carlo (RadiositySolver::evaluateClusterLink); the initial links
// come from a dual walk of the tree (RadiositySolver::linkPair).
// The tree is a function of the patches alone (ties broken by patch index), so a saved solution
// rebuilds it from its mesh.
#include "geometry/Geometry.h"
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rg {

struct PatchMesh;

/// Link endpoints: element indices are >= 0; cluster c is written -2 - c (-1 stays "none").
inline int32_t clusterRef(int c) { return -2 - c; }
inline bool isClusterRef(int32_t s) { return s <= -2; }
inline int clusterOfRef(int32_t s) { return -2 - s; }
/// The link endpoint of a ClusterNode::child entry: a cluster's ref, or the patch (element) index.
inline int32_t childRef(int child) { return child >= 0 ? clusterRef(child) : int32_t(-1 - child); }

/// Per-axis sums s (x+, y+, z+, x-, y-, z-, as ClusterNode::axisArea; entries past 6 unused)
/// projected toward the unit vector w: sum over the axes a of s_b |w_a|, b = a where w_a > 0,
/// else a + 3. With s the sums of A max(+-n_a, 0) this bounds sum A max(0, n . w) from above.
template <class T, size_t N> T axisProjection(const std::array<T, N>& s, const Vec3& w) {
  static_assert(N >= 6, "six axis bins");
  T p(0.0);
  for (int a = 0; a < 3; ++a) p += s[size_t(w[a] > 0 ? a : a + 3)] * std::abs(w[a]);
  return p;
}

struct ClusterNode {
  Bounds box;               ///< of its patches' vertices
  int first = 0, count = 0; ///< its patches: order()[first .. first + count)
  /// >= 0: a cluster; < 0: the patch -1 - child.
  int child[2] = {-1, -1};
  int parent = -1;          ///< -1 for the root
  double area = 0;          ///< sum of its patches' areas
  /// Sum of A max(n_a, 0) and of A max(-n_a, 0) per axis a (x+, y+, z+, x-, y-, z-).
  std::array<double, 6> axisArea{};
};

class ClusterTree {
public:
  ClusterTree() = default;
  /// Over all patches; empty for fewer than 2 patches.
  explicit ClusterTree(const PatchMesh& mesh);

  bool empty() const { return nodes_.empty(); }
  int size() const { return static_cast<int>(nodes_.size()); }
  const ClusterNode& node(int c) const { return nodes_[size_t(c)]; }
  const std::vector<int>& order() const { return order_; }
  /// The smallest cluster holding patch p (-1 if the tree is empty).
  int parentOfPatch(int p) const { return patchParent_.empty() ? -1 : patchParent_[size_t(p)]; }

  /// The patch of cluster c at the fraction u in [0,1) of its area, with u rescaled to [0,1)
  /// within that patch's share (binary search of the prefix areas).
  int samplePatch(int c, double& u) const;
  /// sum over the cluster's patches of A_j max(0, n_j . w), w a unit vector: bounded above by
  /// the axis sums (exact when every normal is axis-aligned).
  double projectedArea(int c, const Vec3& w) const;
  /// Patch p's index in order().
  int positionOf(int p) const { return position_[size_t(p)]; }
  /// Whether the patch p is in cluster c.
  bool contains(int c, int p) const;

private:
  int build(const PatchMesh& mesh, const std::vector<Vec3>& centroid, int first, int count, int parent);
  std::vector<ClusterNode> nodes_;
  std::vector<int> order_;       ///< patches, cluster by cluster
  std::vector<int> position_;    ///< patch -> its index in order_
  std::vector<double> cumArea_;  ///< prefix sums of area over order_ (size n + 1)
  std::vector<int> patchParent_;
};

} // namespace rg
