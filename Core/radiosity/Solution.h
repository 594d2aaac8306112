#pragma once
// The radiosity solution as its own type: the element hierarchy (a quadtree per patch, the
// patches first, in mesh order), the links stored per receiver (CSR), the patch mesh they
// belong to and its ray scene. RadiositySolver builds one; RadiositySolution::restore builds
// one from saved elements and links (the VTK pipeline, files) without a solver. The final
// gather takes a solution, not a solver.
#include "geometry/Geometry.h"
#include "radiosity/Cluster.h"
#include "scene/Meshing.h"
#include <cstdint>
#include <glm/vec2.hpp>
#include <array>
#include <memory>
#include <utility>
#include <vector>

namespace rg {

class RayScene;

enum class VisClass : uint8_t { Full = 0, Partial = 1, Occluded = 2 };
const char* visClassName(VisClass c);

struct Element {
  Polygon poly;
  Vec3 normal{0.0};
  double area = 0;
  int patch = -1;      ///< patch it belongs to
  int parent = -1;     ///< -1 for a patch (level 0)
  int firstChild = -1; ///< 4 children at firstChild..firstChild+3, or -1 for a leaf
  int level = 0;
  RGB rho;             ///< reflectance
  RGB Le;              ///< emitted radiance
  RGB L;               ///< radiance of the current solution (leaf: own; inner: area average)
  RGB Lin;             ///< irradiance gathered over this element's own links, /pi (radiance units)
  bool isLeaf() const { return firstChild < 0; }
};

/// A link carries light from `source` to `receiver`:  Lin_receiver += F * vis * L_source,
/// where F = F(receiver -> source) is the unoccluded form factor.
struct Link {
  /// An element, or a cluster (then the link's transport is spread over the cluster's patches
  /// by orientation: RadiositySolution::receiverShare).
  int32_t receiver = -1;
  int32_t source = -1; ///< an element, or a cluster (isClusterRef, radiosity/Cluster.h)
  float F = 0;         ///< unoccluded form factor receiver -> source (float: 24 bytes a link)
  /// Element source: max - min of the point form factor over the receiver's quadrature points.
  /// Cluster source: the form factor estimated from the cluster's projected area seen from the
  /// receiver's centroid (the refinement oracle's bound when the sampled F is small).
  float Fspread = 0;
  float vis = 0;       ///< visibility estimate in [0,1] (geometry-weighted fraction of rays)
  VisClass cls = VisClass::Occluded;
  uint8_t rays = 0;    ///< shadow rays cast for it (0 if the class was inherited)
  double transport() const { return F * double(vis); }
  bool fromCluster() const { return isClusterRef(source); }
  bool toCluster() const { return isClusterRef(receiver); }
  /// A link to be evaluated: class partial (tested), no rays yet.
  static Link candidate(int32_t receiver, int32_t source) {
    Link l;
    l.receiver = receiver;
    l.source = source;
    l.cls = VisClass::Partial;
    return l;
  }
};

class RadiositySolution {
public:
  /// A solution from saved elements and links: the first mesh.patches.size() elements must
  /// be the patches, in order; parent/child indices must form the quadtrees; link endpoints
  /// must be valid element indices; values finite. Builds the per-receiver index and the ray
  /// scene of the mesh, which must outlive the solution. Throws rg::Error (input) otherwise.
  /// exposure: one value per patch as saved (exposure()); empty for an older file, which then
  /// gets the exposure from its links (sum of A F vis over sum of A F per patch).
  static RadiositySolution restore(const PatchMesh& mesh, std::vector<Element> elements, std::vector<Link> links,
                                   std::vector<double> exposure = {});
  /// The patch's exposure in [0, 1]: the fraction of the solver's shadow rays with an end on it
  /// that were unblocked (1 when unclustered). Cluster radiances weigh patches by area times it.
  double exposure(int patch) const { return exposure_.empty() ? 1.0 : exposure_[size_t(patch)]; }

  const std::vector<Element>& elements() const { return elements_; }
  const std::vector<Link>& links() const { return links_; }
  /// Links whose receiver is element e.
  std::pair<const Link*, const Link*> linksOf(int e) const {
    return {links_.data() + linkOffset_[e], links_.data() + linkOffset_[e + 1]};
  }
  /// Links whose receiver is cluster c.
  std::pair<const Link*, const Link*> linksOfCluster(int c) const {
    const size_t i = elements_.size() + size_t(c);
    return {links_.data() + linkOffset_[i], links_.data() + linkOffset_[i + 1]};
  }
  /// The share of a cluster-receiver link's transport that a unit area of a patch with normal n
  /// receives: the link carries F = (1 / A_R) sum_j A_j F(j -> source) (the receiver cluster's
  /// area-average form factor), and spreads it over the cluster's patches in proportion to their
  /// projected area toward the source, A_R P(n, w) / sum_j A_j P(n_j, w), w the unit vector
  /// from the cluster's box centre to the source and P the per-axis projection of
  /// axisProjection (exact for axis-aligned normals). The shares conserve the link's power
  /// exactly: sum_j A_j share_j = A_R.
  double receiverShare(const Link& l, const Vec3& n) const;
  /// The unit vector from a cluster receiver's box centre to the link's source (0 if they meet).
  Vec3 receiverDirection(const Link& l) const;
  /// Per patch, the radiance units gathered over the links of its cluster ancestors:
  /// sum of receiverShare * F * vis * (the source's radiance seen from the receiver's centre).
  /// Zero for every patch when no link has a cluster receiver.
  void gatherClusterReceivers(std::vector<RGB>& perPatch) const;
  /// Per patch, its share of F * vis over the links of its cluster ancestors, spread as the
  /// gather spreads them: with its own and its elements' links, the patch's closure (1 in a
  /// closed scene).
  std::vector<double> clusterReceiverTransport() const;
  size_t clusterReceiverLinks() const { return clusterReceiverLinks_; }
  const RayScene& rayScene() const { return *rays_; }
  /// The cluster hierarchy over the patches (empty when the solution has no cluster links).
  const ClusterTree& clusters() const { return clusters_; }
  /// Whether some link has a cluster as its source or receiver.
  bool clustered() const { return clusterLinks_ + clusterReceiverLinks_ > 0; }
  size_t clusterLinks() const { return clusterLinks_; }
  /// The radiance a link source carries toward the point x: an element's L; a cluster's
  /// radiance seen from x (clusterRadiance).
  RGB sourceL(int32_t s, const Vec3& x) const {
    return isClusterRef(s) ? clusterRadiance(clusterOfRef(s), x) : elements_[size_t(s)].L;
  }
  /// Cluster c's radiance seen from x: its patches' radiance averaged with the weights of their
  /// projected area toward x, from per-axis sums (sum of A L max(+-n_a, 0)); exact for
  /// axis-aligned normals. The area average if no patch faces x.
  RGB clusterRadiance(int c, const Vec3& x) const;
  /// Cluster c's radiance as a receiver at x with normal n gathers it: the radiances of its
  /// nodes four levels down (clusters: clusterRadiance; patches: L), weighted by their point
  /// form factors from x (cos_x P(w) / r^2, P the projected area toward x). The link's sampled F
  /// gives the magnitude; this gives how the cluster's light is spread over it (a lamp among
  /// ceiling tiles). clusterRadiance if no node faces x.
  RGB clusterRadianceSeen(int c, const Vec3& x, const Vec3& n) const;
  /// The same seen by cluster r (from its box centre; its projected area toward each node, per
  /// unit of its area, in place of the receiver's cosine).
  RGB clusterRadianceSeenByCluster(int c, int r) const;
  /// The largest channel of any patch radiance in cluster c (the refinement oracle's bound).
  double clusterMaxRadiance(int c) const { return clusterLmax_[size_t(c)]; }
  /// Cluster c's mean radiance (its patches by A * exposure, all orientations; max channel) and
  /// the mean absolute deviation of its patches' radiance from it, by the same weights (max
  /// channel): how far a wrongly weighted mean of the cluster can be off. As of the start of the
  /// last refinement pass while solving; of the final radiance after solve() and restore().
  double clusterMeanRadiance(int c) const { return clusterLmean_[size_t(c)]; }
  double clusterRadianceDeviation(int c) const { return clusterLdev_[size_t(c)]; }
  /// A point to draw a link endpoint at (an element's centroid, a cluster's box centre).
  Vec3 sourceCentroid(int32_t s) const;
  /// A link endpoint's projected area toward the unit vector u: A max(0, n . u) for an element,
  /// ClusterTree::projectedArea for a cluster.
  double endpointProjectedArea(int32_t s, const Vec3& u) const;
  /// The area of a link endpoint (an element's, or a cluster's patches').
  double endpointArea(int32_t s) const {
    return isClusterRef(s) ? clusters_.node(clusterOfRef(s)).area : elements_[size_t(s)].area;
  }
  const PatchMesh& mesh() const { return *mesh_; }
  int patches() const { return static_cast<int>(mesh_->patches.size()); }
  int patchSourceFace(int patch) const { return mesh_->patches[patch].sourceFace; }
  /// Leaf element under element e that contains point y (y in e's plane): from the patch's
  /// parameters of y, down the children in the order the solver subdivides them, O(1) a level.
  int locateLeaf(int e, const Vec3& y) const;

private:
  friend class RadiositySolver;
  explicit RadiositySolution(const PatchMesh& mesh);
  /// Sorts the links by receiver (stable; elements, then clusters) and builds linkOffset_.
  void buildIndex();
  /// For each patch, the sum over the links of its cluster ancestors of receiverShare(l, n_p) *
  /// value(l) (the bins of the per-axis projection, pushed down the tree).
  template <class Value> void pushToPatches(Value&& value, std::vector<RGB>& perPatch) const;
  /// A node's (cluster or patch) weight in the spread of a cluster receiver's link: its projected
  /// area toward the source's centre, times the source's toward it, over the squared distance.
  double pushWeight(int32_t node, const Link& l) const;
  /// pushWeight's factor of the source, seen from a node centred at `at`: the source's projected
  /// area toward it over the squared distance, with u the unit vector from `at` to the source.
  /// False (and nothing set) where `at` is the source's centre.
  bool sourceWeight(const Vec3& at, const Link& l, Vec3& u, double& w) const;
  /// clusterRadianceSeen's sum, with recv(u) the receiver's factor toward u (unit, from a node
  /// to x).
  template <class ReceiverFactor> RGB radianceSeen(int c, const Vec3& x, ReceiverFactor&& recv) const;
  void buildFrames();  ///< the patches' 2D frames for locateLeaf (the patches must exist)
  void pullClusters();  ///< clusterL_ from the patches' L, bottom-up
  /// clusterLmean_ and clusterLdev_ from the patches' L (after pullClusters; O(n log n)).
  void updateClusterDeviation();
  /// Each patch's exposure: sum of A F vis over sum of A F over the links its elements receive
  /// (by reciprocity, how much of it the rest of the scene sees; 0 for a ceiling tile hidden
  /// behind a lamp). Cluster radiances average patches with the weights A * exposure, so that
  /// hidden area does not dilute a visible lamp. 1 for a patch with no links.
  void updateExposure();
  // Parameters of y in patch p: barycentric (b1, b2) for a triangle, bilinear (u, v) for a
  // quad (Newton's method in the patch's plane from its precomputed 2D corners; one step for a
  // parallelogram).
  struct PatchFrame {
    Vec3 o, t, b;
    glm::dvec2 q1, q2, q3;
    double det = 0;  // triangles and parallelograms: the 2x2 determinant of (q1, q3 or q2)
    bool tri = false, parallelogram = false;
  };
  void patchParams(int patch, const Vec3& y, double& a, double& b) const;

  const PatchMesh* mesh_;
  std::shared_ptr<const RayScene> rays_;
  std::vector<Element> elements_;
  std::vector<Link> links_;
  std::vector<int> linkOffset_;
  std::vector<PatchFrame> frames_;
  /// Per element, its first child (-1: a leaf), copied from the elements by buildIndex, so that
  /// locateLeaf's descent reads 4 bytes a level rather than an Element's cache lines (it was a
  /// quarter of nee's render time on the Cornell box).
  std::vector<int32_t> firstChild_;
  /// Per element, its polygon's centroid, kept by buildIndex for sourceCentroid (the sweeps ask
  /// for the centroids of every cluster link's ends, and a quad's area centroid takes square
  /// roots); elements made since are computed on demand, the same numbers.
  std::vector<Vec3> centroid_;
  ClusterTree clusters_;
  /// Per cluster: sum of A L max(n_a, 0) for the axes x+, y+, z+, x-, y-, z-, and (7th) of A L.
  std::vector<std::array<RGB, 7>> clusterL_;
  /// Per cluster: the same sums of A * exposure (the weights of clusterRadiance).
  std::vector<std::array<double, 7>> clusterA_;
  std::vector<double> clusterLmax_;
  std::vector<double> clusterLmean_, clusterLdev_;
  /// radianceSeen's geometry, prepared by pullClusters: per cluster its nodes kSeenDepth levels
  /// down (CSR, in the order of the walk), each node's box centre, and per patch what it reads
  /// of the patch in one place (its centroid and normal; its area times exposure and its
  /// radiance, refreshed by pullClusters): 80 bytes where an Element's lines, the exposure and
  /// the centroid were four reads apart (the sweeps of a big scene walk these for every link
  /// from a cluster).
  std::vector<int> seenOffset_, seenNodes_;
  std::vector<Vec3> nodeCentre_;
  struct SeenPatch {
    Vec3 centroid, normal;
    double aw;
    RGB L;
  };
  std::vector<SeenPatch> seenPatch_;
  void prepareSeen();
  std::vector<double> exposure_;  ///< per patch (empty: all 1)
  size_t clusterLinks_ = 0;    ///< links with a cluster source (counted by buildIndex)
  size_t clusterReceiverLinks_ = 0;  ///< links with a cluster receiver
  std::vector<double> pushNorm_;     ///< per cluster-receiver link (buildIndex; pushToPatches)
};

/// Inverse of the bilinear map (u,v) -> u(1-v) q1 + uv q2 + (1-u)v q3 (q0 at the origin) at X,
/// by Newton's method from the centre.
void inverseBilinear(const glm::dvec2& q1, const glm::dvec2& q2, const glm::dvec2& q3, const glm::dvec2& X,
                     double& u, double& v);

/// The ray scene of a mesh's patches (one Embree scene; see geometry/RayScene.h).
std::shared_ptr<const RayScene> makeRayScene(const PatchMesh& mesh);

} // namespace rg
