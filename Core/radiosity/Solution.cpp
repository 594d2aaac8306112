#include "radiosity/Solution.h"
#include "Error.h"
#include "geometry/RayScene.h"

#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

namespace rg {

RadiositySolution::RadiositySolution(const PatchMesh& mesh) : mesh_(&mesh) {}

void inverseBilinear(const glm::dvec2& q1, const glm::dvec2& q2, const glm::dvec2& q3, const glm::dvec2& X,
                     double& u, double& v) {
  u = 0.5;
  v = 0.5;
  for (int it = 0; it < 20; ++it) {
    glm::dvec2 r = u * (1 - v) * q1 + u * v * q2 + (1 - u) * v * q3 - X;
    glm::dvec2 fu = (1 - v) * q1 + v * (q2 - q3);
    glm::dvec2 fv = (1 - u) * q3 + u * (q2 - q1);
    double det = fu.x * fv.y - fu.y * fv.x;
    if (!(std::abs(det) > 0)) break;
    double du = (r.x * fv.y - r.y * fv.x) / det, dv = (fu.x * r.y - fu.y * r.x) / det;
    u -= du;
    v -= dv;
    if (std::abs(du) + std::abs(dv) < 1e-13) break;
  }
}


void RadiositySolution::buildFrames() {
  const auto& el = elements_;
  frames_.resize(patches());
  for (int p = 0; p < patches(); ++p) {
    PatchFrame& f = frames_[p];
    const Polygon& poly = el[p].poly;
    f.o = poly.v[0];
    makeFrame(el[p].normal, f.t, f.b);
    auto P2 = [&](const Vec3& v) { return glm::dvec2(glm::dot(v - f.o, f.t), glm::dot(v - f.o, f.b)); };
    f.q1 = P2(poly.v[1]);
    f.q2 = P2(poly.v[2]);
    f.tri = poly.n == 3;
    if (f.tri) {
      f.det = f.q1.x * f.q2.y - f.q1.y * f.q2.x;
    } else {
      f.q3 = P2(poly.v[3]);
      glm::dvec2 dd = f.q2 - f.q1 - f.q3;
      f.parallelogram = std::abs(dd.x) + std::abs(dd.y) <= 1e-12 * (std::abs(f.q2.x) + std::abs(f.q2.y));
      f.det = f.q1.x * f.q3.y - f.q1.y * f.q3.x;
    }
  }
}

void RadiositySolution::patchParams(int p, const Vec3& y, double& a, double& b) const {
  const PatchFrame& f = frames_[p];
  const glm::dvec2 X(glm::dot(y - f.o, f.t), glm::dot(y - f.o, f.b));
  if (f.tri || f.parallelogram) {
    const glm::dvec2& e2 = f.tri ? f.q2 : f.q3;
    a = f.det != 0 ? (X.x * e2.y - X.y * e2.x) / f.det : 0;
    b = f.det != 0 ? (f.q1.x * X.y - f.q1.y * X.x) / f.det : 0;
    return;
  }
  inverseBilinear(f.q1, f.q2, f.q3, X, a, b);
}

// Descends the quadtree with the parameters of y: children are the bilinear quarters of a quad
// (index 2j+i for the quarter [i/2,(i+1)/2] x [j/2,(j+1)/2]) and the midpoint triangles of a
// triangle (corner v0, v1, v2, then the middle one), exactly as RadiositySolver::subdivide makes
// them, so each level is O(1) with no geometry.
int RadiositySolution::locateLeaf(int e, const Vec3& y) const {
  const auto& el = elements_;
  if (el[size_t(e)].isLeaf()) return e;
  // The compact child index when it is current (buildIndex; the solver adds elements between).
  const int32_t* child = firstChild_.size() == el.size() ? firstChild_.data() : nullptr;
  auto firstChild = [&](int i) { return child ? child[i] : el[size_t(i)].firstChild; };
  // Descend from the patch (y inside e is inside its patch, and the patch's parameters of y
  // map exactly down the tree), so only patches need a precomputed frame.
  e = el[size_t(e)].patch;
  double a, b;
  patchParams(e, y, a, b);
  if (!frames_[size_t(e)].tri) {
    // Level k's quarter is bit k of the binary expansions of a and b, read from 62-bit fixed
    // point: a * 2^62 is exact and its floor keeps the expansion's first 62 bits (a = 1, all
    // ones, saturates to 2^62 - 1), so this is the halving a >= 1/2, a <- 2a - i exactly, with
    // no chain of floating-point operations from level to level.
    constexpr double kScale = 0x1p62;
    constexpr uint64_t kMax = (uint64_t(1) << 62) - 1;
    const uint64_t A = std::min(uint64_t(std::clamp(a, 0.0, 1.0) * kScale), kMax);
    const uint64_t B = std::min(uint64_t(std::clamp(b, 0.0, 1.0) * kScale), kMax);
    int shift = 61;  // (62 levels: far below any element double-precision geometry can make)
    for (int c = firstChild(e); c >= 0 && shift >= 0; c = firstChild(e), --shift) {
      const int i = int((A >> shift) & 1u), j = int((B >> shift) & 1u);
      e = c + 2 * j + i;
    }
  } else {
    for (int c = firstChild(e); c >= 0; c = firstChild(e)) {
      const double b0 = 1 - a - b;
      int k;
      double na, nb;
      if (b0 >= 0.5) { k = 0; na = 2 * a; nb = 2 * b; }
      else if (a >= 0.5) { k = 1; na = 2 * a - 1; nb = 2 * b; }
      else if (b >= 0.5) { k = 2; na = 2 * a; nb = 2 * b - 1; }
      else { k = 3; na = 2 * (a + b) - 1; nb = 1 - 2 * a; }
      e = c + k;
      a = na;
      b = nb;
    }
  }
  return e;
}


std::shared_ptr<const RayScene> makeRayScene(const PatchMesh& mesh) {
  std::vector<Polygon> polys;
  polys.reserve(mesh.patches.size());
  for (const Patch& p : mesh.patches) polys.push_back(p.poly);
  return std::make_shared<const RayScene>(polys);
}

void RadiositySolution::updateExposure() {
  if (clusters_.empty()) return;
  std::vector<double> num(size_t(patches()), 0.0), den(size_t(patches()), 0.0);
  for (const Link& l : links_) {
    if (l.toCluster()) continue;
    const Element& r = elements_[size_t(l.receiver)];
    num[size_t(r.patch)] += r.area * l.transport();
    den[size_t(r.patch)] += r.area * l.F;
  }
  exposure_.assign(size_t(patches()), 1.0);
  for (size_t p = 0; p < exposure_.size(); ++p)
    if (den[p] > 0) exposure_[p] = std::clamp(num[p] / den[p], 0.0, 1.0);
}

Vec3 RadiositySolution::receiverDirection(const Link& l) const {
  const Vec3 d = sourceCentroid(l.source) - sourceCentroid(l.receiver);
  const double len = glm::length(d);
  return len > 0 ? d / len : Vec3(0.0);
}

namespace {
// Sum over the axes a of |w_a| max(0, s_a n_a), s_a the sign of w_a: a unit area's per-axis
// projection toward w (axisProjection of one patch's bins, per unit area).
double unitProjection(const Vec3& n, const Vec3& w) {
  double p = 0;
  for (int a = 0; a < 3; ++a) p += std::abs(w[a]) * std::max(0.0, w[a] > 0 ? n[a] : -n[a]);
  return p;
}
}  // namespace

double RadiositySolution::receiverShare(const Link& l, const Vec3& n) const {
  const ClusterNode& nd = clusters_.node(clusterOfRef(l.receiver));
  const Vec3 w = receiverDirection(l);
  const double P = axisProjection(nd.axisArea, w);
  return P > 0 ? nd.area * unitProjection(n, w) / P : 0.0;
}

namespace {
// A cluster receiver's link is spread over its nodes this many levels down (patches met on the
// way stay), by their point form factors toward the source, and then within each node by
// orientation (clusterRadianceSeen weighs the source side the same way). The depth hardly moves
// the power: on the Cornell box at 1,281 patches the reflected power against all pairs was
// -1.37% spread at the receiver itself, -1.43% four levels down, -1.44% seven (measured before
// the exposure counts, at --partial-refine 1); each level doubles the push's cost per link.
constexpr int kPushDepth = 2;
}  // namespace

double RadiositySolution::endpointProjectedArea(int32_t s, const Vec3& u) const {
  if (isClusterRef(s)) return clusters_.projectedArea(clusterOfRef(s), u);
  const Element& e = elements_[size_t(s)];
  return e.area * std::max(0.0, glm::dot(e.normal, u));
}

bool RadiositySolution::sourceWeight(const Vec3& at, const Link& l, Vec3& u, double& w) const {
  const Vec3 d = sourceCentroid(l.source) - at;
  const double d2 = glm::dot(d, d);
  if (!(d2 > 0)) return false;
  u = d / std::sqrt(d2);
  w = endpointProjectedArea(l.source, -u) / d2;
  return true;
}

double RadiositySolution::pushWeight(int32_t node, const Link& l) const {
  Vec3 u;
  double w;
  return sourceWeight(sourceCentroid(node), l, u, w) ? endpointProjectedArea(node, u) * w : 0.0;
}

template <class Value> void RadiositySolution::pushToPatches(Value&& value, std::vector<RGB>& perPatch) const {
  const int nc = clusters_.size();
  perPatch.assign(size_t(patches()), RGB(0.0));
  if (clusterReceiverLinks_ == 0 || nc == 0) return;
  const size_t ne = elements_.size();
  const size_t first = size_t(linkOffset_[ne]);  // the cluster receivers' links follow the elements'
  const size_t m = links_.size() - first;
  // Pass 1, per link: its value (the sum of its push weights, pushNorm_, is geometry: kept by
  // buildIndex).
  std::vector<RGB> val(m);
  tbb::parallel_for(size_t(0), m, [&](size_t i) { val[i] = value(links_[first + i]); });
  const std::vector<double>& norm = pushNorm_;
  // Pass 2, per node that some receiver pushes to (clusters exactly kPushDepth below it, patches
  // at most that far): its fraction of each such link, into per-axis bins (x+, y+, z+, x-, y-,
  // z-) of value * A_R f / P(u) |u_a| for a cluster (spread by orientation below), or straight to
  // a patch as value * A_R f / A_patch.
  std::vector<std::array<RGB, 6>> bins(static_cast<size_t>(nc));
  // A node's fraction of a link is A_R pushWeight / norm, and pushWeight is the node's projected
  // area toward the source times the source's toward the node over d^2: the node's own factor is
  // what the bins (P below) or the patch's area then divide out, so it is left out here. Returns
  // the rest, with u the unit vector from the node to the source; false where nothing is pushed.
  auto share = [&](const Vec3& at, const Link* l, Vec3& u, double& rest) {
    const size_t i = size_t(l - links_.data()) - first;
    double w;
    if (!(norm[i] > 0) || !sourceWeight(at, *l, u, w)) return false;
    rest = clusters_.node(clusterOfRef(l->receiver)).area * w / norm[i];
    return true;
  };
  tbb::parallel_for(0, nc, [&](int c) {
    std::array<RGB, 6> b;
    b.fill(RGB(0.0));
    int r = c;
    for (int up = 0; up < kPushDepth && r >= 0; ++up) r = clusters_.node(r).parent;
    if (r >= 0) {
      const ClusterNode& nd = clusters_.node(c);
      const Vec3 centre = sourceCentroid(clusterRef(c));
      auto [lb, le] = linksOfCluster(r);
      for (const Link* l = lb; l != le; ++l) {
        Vec3 u;
        double rest;
        if (!share(centre, l, u, rest) || !(axisProjection(nd.axisArea, u) > 0)) continue;
        const RGB v = val[size_t(l - links_.data()) - first] * rest;
        for (int a = 0; a < 3; ++a) b[size_t(u[a] > 0 ? a : a + 3)] += v * std::abs(u[a]);
      }
    }
    bins[size_t(c)] = b;
  });
  // Parents have smaller indices than their children: top-down is low to high.
  for (int c = 1; c < nc; ++c) {
    const int par = clusters_.node(c).parent;
    for (int a = 0; a < 6; ++a) bins[size_t(c)][size_t(a)] += bins[size_t(par)][size_t(a)];
  }
  tbb::parallel_for(0, patches(), [&](int p) {
    const int c = clusters_.parentOfPatch(p);
    if (c < 0) return;
    const Element& e = elements_[size_t(p)];
    const Vec3& n = e.normal;
    const Vec3 at = sourceCentroid(p);
    RGB g(0.0);
    for (int a = 0; a < 3; ++a)
      g += bins[size_t(c)][size_t(a)] * std::max(0.0, n[a]) + bins[size_t(c)][size_t(a) + 3] * std::max(0.0, -n[a]);
    // The links of the receivers at most kPushDepth above the patch push to it directly.
    int r = c;
    for (int up = 1; up <= kPushDepth && r >= 0; ++up, r = clusters_.node(r).parent) {
      auto [lb, le] = linksOfCluster(r);
      for (const Link* l = lb; l != le; ++l) {
        Vec3 u;
        double rest;
        if (share(at, l, u, rest)) g += val[size_t(l - links_.data()) - first] * (rest * std::max(0.0, glm::dot(n, u)));
      }
    }
    perPatch[size_t(p)] = g;
  });
}

void RadiositySolution::gatherClusterReceivers(std::vector<RGB>& perPatch) const {
  pushToPatches(
      [&](const Link& l) {
        const RGB L = isClusterRef(l.source) ? clusterRadianceSeenByCluster(clusterOfRef(l.source), clusterOfRef(l.receiver))
                                             : elements_[size_t(l.source)].L;
        return L * l.transport();
      },
      perPatch);
}

std::vector<double> RadiositySolution::clusterReceiverTransport() const {
  std::vector<RGB> perPatch;
  pushToPatches([](const Link& l) { return RGB(l.transport()); }, perPatch);
  std::vector<double> t(perPatch.size());
  for (size_t p = 0; p < t.size(); ++p) t[p] = perPatch[p].r;
  return t;
}

void RadiositySolution::pullClusters() {
  const size_t nc = size_t(clusters_.size());
  if (seenOffset_.size() != nc + 1) prepareSeen();
  clusterL_.resize(nc);
  clusterA_.resize(nc);
  clusterLmax_.resize(nc);
  // Children have larger indices than their parent: bottom-up is high to low.
  for (int c = clusters_.size() - 1; c >= 0; --c) {
    const ClusterNode& nd = clusters_.node(c);
    std::array<RGB, 7> sum;
    sum.fill(RGB(0.0));
    std::array<double, 7> area{};
    double lmax = 0;
    for (int k : nd.child) {
      if (k >= 0) {
        for (int a = 0; a < 7; ++a) {
          sum[size_t(a)] += clusterL_[size_t(k)][size_t(a)];
          area[size_t(a)] += clusterA_[size_t(k)][size_t(a)];
        }
        lmax = std::max(lmax, clusterLmax_[size_t(k)]);
        continue;
      }
      const int p = -1 - k;
      const Element& e = elements_[size_t(p)];
      lmax = std::max(lmax, e.L.maxc());
      const double aw = e.area * (exposure_.empty() ? 1.0 : exposure_[size_t(p)]);
      const RGB al = e.L * aw;
      seenPatch_[size_t(p)].aw = aw;
      seenPatch_[size_t(p)].L = e.L;
      for (int a = 0; a < 3; ++a) {
        const double up = std::max(e.normal[a], 0.0), down = std::max(-e.normal[a], 0.0);
        sum[size_t(a)] += al * up;
        sum[size_t(a) + 3] += al * down;
        area[size_t(a)] += aw * up;
        area[size_t(a) + 3] += aw * down;
      }
      sum[6] += al;
      area[6] += aw;
    }
    clusterL_[size_t(c)] = sum;
    clusterA_[size_t(c)] = area;
    clusterLmax_[size_t(c)] = lmax;
  }
}

void RadiositySolution::updateClusterDeviation() {
  const int nc = clusters_.size();
  clusterLmean_.assign(size_t(nc), 0.0);
  clusterLdev_.assign(size_t(nc), 0.0);
  const auto& order = clusters_.order();
  tbb::parallel_for(0, nc, [&](int c) {
    const ClusterNode& nd = clusters_.node(c);
    const double A = clusterA_[size_t(c)][6];
    if (!(A > 0)) return;
    const RGB mean = clusterL_[size_t(c)][6] * (1.0 / A);
    double dev = 0;
    for (int i = nd.first; i < nd.first + nd.count; ++i) {
      const int p = order[size_t(i)];
      const Element& e = elements_[size_t(p)];
      const double aw = e.area * (exposure_.empty() ? 1.0 : exposure_[size_t(p)]);
      double d = 0;
      for (int ch = 0; ch < 3; ++ch) d = std::max(d, std::abs(e.L[ch] - mean[ch]));
      dev += aw * d;
    }
    clusterLmean_[size_t(c)] = mean.maxc();
    clusterLdev_[size_t(c)] = dev / A;
  });
}

RGB RadiositySolution::clusterRadiance(int c, const Vec3& x) const {
  const ClusterNode& nd = clusters_.node(c);
  const std::array<RGB, 7>& s = clusterL_[size_t(c)];
  const std::array<double, 7>& A = clusterA_[size_t(c)];
  Vec3 w = x - 0.5 * (nd.box.lo + nd.box.hi);
  const double len = glm::length(w);
  if (len > 0) {
    w /= len;
    const double den = axisProjection(A, w);
    if (den > 0) return axisProjection(s, w) / den;
  }
  return A[6] > 0 ? s[6] / A[6] : RGB(0.0);
}

namespace {
// clusterRadianceSeen weighs the nodes this many levels below the link's cluster (patches met
// on the way stay). Measured on the Cornell box at 1,281 patches, the reflected power against
// all pairs: depth 2 -1.0%, 3 -0.56%, 4 -0.27%; each level doubles the sweeps' cost of a
// cluster link.
constexpr int kSeenDepth = 4;
}  // namespace

void RadiositySolution::prepareSeen() {
  const int nc = clusters_.size();
  seenOffset_.assign(size_t(nc) + 1, 0);
  seenNodes_.clear();
  nodeCentre_.resize(size_t(nc));
  for (int c = 0; c < nc; ++c) {
    const Bounds& b = clusters_.node(c).box;
    nodeCentre_[size_t(c)] = 0.5 * (b.lo + b.hi);
    int stack[kSeenDepth + 2], depth[kSeenDepth + 2], top = 0;
    stack[top] = c;
    depth[top++] = 0;
    while (top > 0) {
      --top;
      const int k = stack[top], d = depth[top];
      if (k < 0 || d == kSeenDepth) {
        seenNodes_.push_back(k);
        continue;
      }
      for (int ch : clusters_.node(k).child) {
        stack[top] = ch;
        depth[top++] = d + 1;
      }
    }
    seenOffset_[size_t(c) + 1] = int(seenNodes_.size());
  }
  seenPatch_.resize(mesh_ ? mesh_->patches.size() : 0);
  for (size_t p = 0; p < seenPatch_.size(); ++p) {
    seenPatch_[p].centroid = elements_[p].poly.centroid();
    seenPatch_[p].normal = elements_[p].normal;
  }
}

template <class ReceiverFactor>
RGB RadiositySolution::radianceSeen(int c, const Vec3& x, ReceiverFactor&& recv) const {
  const int* nodes = seenNodes_.data() + seenOffset_[size_t(c)];
  const int m = seenOffset_[size_t(c) + 1] - seenOffset_[size_t(c)];
  RGB num(0.0);
  double den = 0;
  for (int i = 0; i < m; ++i) {
    const int k = nodes[i];
    if (k < 0) {
      const SeenPatch& e = seenPatch_[size_t(-1 - k)];
      const Vec3 w = x - e.centroid;
      const double d2 = glm::dot(w, w);
      if (!(d2 > 0)) continue;
      const double len = std::sqrt(d2);
      const Vec3 u = w / len;
      const double g = std::max(0.0, glm::dot(e.normal, u)) * recv(u) / d2;
      num += e.L * (e.aw * g);
      den += e.aw * g;
      continue;
    }
    const Vec3 w = x - nodeCentre_[size_t(k)];
    const double d2 = glm::dot(w, w);
    if (!(d2 > 0)) continue;
    const double len = std::sqrt(d2);
    // The node's exposed projected area toward x times the receiver's factor / r^2 (its point
    // form factor), and the same sums weighted by radiance: clusterRadiance's quotient, times
    // that factor.
    const Vec3 u = w / len;
    const double f = recv(u) / d2;
    const double g = axisProjection(clusterA_[size_t(k)], u) * f;
    if (!(g > 0)) continue;
    num += axisProjection(clusterL_[size_t(k)], u) * f;
    den += g;
  }
  return den > 0 ? num / den : clusterRadiance(c, x);
}

RGB RadiositySolution::clusterRadianceSeen(int c, const Vec3& x, const Vec3& n) const {
  // cos at the receiver, u pointing from the node to x.
  return radianceSeen(c, x, [&](const Vec3& u) { return std::max(0.0, -glm::dot(n, u)); });
}

RGB RadiositySolution::clusterRadianceSeenByCluster(int c, int r) const {
  const ClusterNode& nr = clusters_.node(r);
  const Vec3 x = 0.5 * (nr.box.lo + nr.box.hi);
  // The receiver cluster's projected area toward the node, per unit of its area.
  return radianceSeen(c, x, [&](const Vec3& u) { return axisProjection(nr.axisArea, -u) / nr.area; });
}

Vec3 RadiositySolution::sourceCentroid(int32_t s) const {
  if (!isClusterRef(s)) return size_t(s) < centroid_.size() ? centroid_[size_t(s)] : elements_[size_t(s)].poly.centroid();
  const int c = clusterOfRef(s);
  if (size_t(c) < nodeCentre_.size()) return nodeCentre_[size_t(c)];  // (prepareSeen: the same numbers)
  const Bounds& b = clusters_.node(c).box;
  return 0.5 * (b.lo + b.hi);
}

void RadiositySolution::buildIndex() {
  const int32_t ne = static_cast<int32_t>(elements_.size());
  // Element receivers by index, then cluster receivers by cluster.
  auto key = [ne](int32_t r) { return r >= 0 ? r : ne + clusterOfRef(r); };
  std::stable_sort(links_.begin(), links_.end(),
                   [&](const Link& a, const Link& b) { return key(a.receiver) < key(b.receiver); });
  firstChild_.resize(elements_.size());
  for (size_t i = 0; i < elements_.size(); ++i) firstChild_[i] = elements_[i].firstChild;
  const size_t known = std::min(centroid_.size(), elements_.size());  // (elements are only appended)
  centroid_.resize(elements_.size());
  tbb::parallel_for(known, elements_.size(), [&](size_t i) { centroid_[i] = elements_[i].poly.centroid(); });
  linkOffset_.assign(elements_.size() + size_t(clusters_.size()) + 1, 0);
  clusterLinks_ = clusterReceiverLinks_ = 0;
  for (const Link& l : links_) {
    linkOffset_[size_t(key(l.receiver)) + 1]++;
    clusterLinks_ += l.fromCluster();
    clusterReceiverLinks_ += l.toCluster();
  }
  for (size_t i = 0; i + 1 < linkOffset_.size(); ++i) linkOffset_[i + 1] += linkOffset_[i];
  // Per cluster-receiver link, the sum of its push weights over the receiver's nodes
  // kPushDepth levels down (pushToPatches' normalisation).
  const size_t first = size_t(linkOffset_[elements_.size()]), m = links_.size() - first;
  pushNorm_.assign(m, 0.0);
  tbb::parallel_for(size_t(0), m, [&](size_t i) {
    const Link& l = links_[first + i];
    int32_t stack[kPushDepth + 2];
    int depth[kPushDepth + 2], top = 0;
    stack[top] = l.receiver;
    depth[top++] = 0;
    double sum = 0;
    while (top > 0) {
      --top;
      const int32_t k = stack[top];
      const int d = depth[top];
      if (!isClusterRef(k) || d == kPushDepth) { sum += pushWeight(k, l); continue; }
      for (int ch : clusters_.node(clusterOfRef(k)).child) {
        stack[top] = childRef(ch);
        depth[top++] = d + 1;
      }
    }
    pushNorm_[i] = sum;
  });
}

RadiositySolution RadiositySolution::restore(const PatchMesh& mesh, std::vector<Element> el, std::vector<Link> links,
                                             std::vector<double> exposure) {

  const int P = static_cast<int>(mesh.patches.size());
  const int n = static_cast<int>(el.size());
  if (n < P) throw Error("restore: fewer elements than patches");
  for (int i = 0; i < n; ++i) {
    const Element& e = el[i];
    if ((i < P) != (e.parent < 0)) throw Error("restore: element " + std::to_string(i) + " has a wrong parent");
    if (e.parent >= n || (e.firstChild >= 0 && (e.firstChild > n - 4 || e.firstChild <= i)) ||
        e.patch < 0 || e.patch >= P)
      throw Error("restore: element " + std::to_string(i) + " has out-of-range indices");
    if (e.poly.n != 3 && e.poly.n != 4) throw Error("restore: element " + std::to_string(i) + " is not a triangle or quad");
    if (e.firstChild >= 0)
      for (int k = 0; k < 4; ++k)
        if (el[e.firstChild + k].parent != i) throw Error("restore: children of element " + std::to_string(i) + " disagree");
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(e.L[c]) || !std::isfinite(e.Le[c]) || !std::isfinite(e.rho[c]))
        throw Error("restore: element " + std::to_string(i) + " has non-finite values");
  }
  RadiositySolution s(mesh);
  // Cluster sources: the tree is rebuilt from the mesh (it depends on the patches alone).
  if (std::any_of(links.begin(), links.end(), [](const Link& l) { return l.fromCluster() || l.toCluster(); }))
    s.clusters_ = ClusterTree(mesh);
  const int nc = s.clusters_.size();
  for (const Link& l : links)
    if (l.receiver >= n || (l.receiver < 0 && !l.toCluster()) || (l.toCluster() && clusterOfRef(l.receiver) >= nc) ||
        l.source >= n || (l.source < 0 && !l.fromCluster()) || (l.fromCluster() && clusterOfRef(l.source) >= nc) ||
        l.source == l.receiver || !std::isfinite(l.F) || !(l.vis >= 0 && l.vis <= 1))
      throw Error("restore: a link has invalid endpoints or values");
  s.elements_ = std::move(el);
  s.links_ = std::move(links);
  s.buildIndex();
  s.buildFrames();
  if (!s.clusters_.empty() && exposure.size() == size_t(P)) {
    for (double& x : exposure)
      if (!(x >= 0 && x <= 1)) throw Error("restore: an exposure is not in [0, 1]");
    s.exposure_ = std::move(exposure);
  } else {
    s.updateExposure();
  }
  s.pullClusters();
  if (!s.clusters_.empty()) s.updateClusterDeviation();
  s.rays_ = makeRayScene(mesh);
  return s;
}

} // namespace rg
