// Links: the shadow-ray pairs and form factors of a link, the initial dual walk of the cluster
// tree, the refinement oracle and the refinement passes of RadiositySolver (the solve, its
// sweeps and push-pull are in Radiosity.cpp, the closure correction in Closure.cpp).
#include "radiosity/Radiosity.h"
#include "Error.h"
#include "geometry/FormFactor.h"
#include "geometry/RayScene.h"
#include "radiosity/Shaft.h"

#include <tbb/parallel_for.h>
#include <algorithm>
#include <limits>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace rg {

namespace {
// splitmix64: a counter-based stream per link, so results do not depend on thread scheduling.
struct LinkRng {
  uint64_t s;
  LinkRng(uint64_t seed, uint64_t a, uint64_t b) : s(seed) {
    s = mix(s ^ mix(a + 0x9E3779B97F4A7C15ull)) ^ mix(b + 0xD1B54A32D192ED03ull);
  }
  static uint64_t mix(uint64_t z) {
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  uint64_t next() { return mix(s += 0x9E3779B97F4A7C15ull); }
  double uniform() { return double(next() >> 11) * 0x1.0p-53; }
};

// The shadow-ray pairs of a link: k x k stratified points x on the receiver, paired with the
// strata of the source by a permutation, from the link's own stream (seed, receiver, source).
// sampleReceiver(s1, s2, nx) and sampleSource(s1, s2, ny) map a stratified pair to a point on
// the receiver or the source and its normal. Sums G' = cos_x cos_y r^2 / r^4 over the pairs
// that face each other, and over those also visible.
struct PairTally {
  int pairs = 0, contrib = 0, seen = 0;
  double g = 0, gVisible = 0;
};
template <class SampleReceiver, class SampleSource, class OnPair>
PairTally castPairs(const Link& l, uint64_t seed, int visRays, const RayScene& rays, SampleReceiver&& sampleReceiver,
                    SampleSource&& sampleSource, OnPair&& onPair) {
  const int k = std::max(1, int(std::lround(std::sqrt(double(visRays)))));
  PairTally t;
  t.pairs = k * k;
  LinkRng rng(seed, uint64_t(int64_t(l.receiver)), uint64_t(int64_t(l.source)));
  int perm[256];
  std::iota(perm, perm + t.pairs, 0);
  for (int i = t.pairs - 1; i > 0; --i) std::swap(perm[i], perm[rng.next() % uint64_t(i + 1)]);
  for (int i = 0; i < t.pairs; ++i) {
    const int ri = i, si = perm[i];
    // Draw in a fixed order (the order of evaluation of function arguments is unspecified).
    const double a1 = rng.uniform(), a2 = rng.uniform(), b1 = rng.uniform(), b2 = rng.uniform();
    Vec3 nx, ny;
    const Vec3 x = sampleReceiver((ri % k + a1) / k, (ri / k + a2) / k, nx);
    const Vec3 y = sampleSource((si % k + b1) / k, (si / k + b2) / k, ny);
    const Vec3 d = y - x;
    const double d2 = glm::dot(d, d);
    if (!(d2 > 0)) continue;
    const double cx = glm::dot(d, nx), cy = -glm::dot(d, ny);
    if (cx <= 0 || cy <= 0) continue;
    const double g = cx * cy / (d2 * d2);
    ++t.contrib;
    t.g += g;
    const bool v = rays.visible(x, nx, y, ny);
    if (v) { t.gVisible += g; ++t.seen; }
    onPair(v);
  }
  return t;
}

// The bounding box of a link endpoint and its diagonal.
Bounds polyBounds(const Polygon& p) {
  Bounds b;
  for (int m = 0; m < p.n; ++m) b.extend(p.v[size_t(m)]);
  return b;
}
double boxGap(const Bounds& a, const Bounds& b) {
  const Vec3 d = glm::max(Vec3(0.0), glm::max(a.lo - b.hi, b.lo - a.hi));
  return glm::length(d);
}
// Whether some corner of the box lies strictly in front of the plane through p0 with normal n.
bool boxInFront(const Bounds& box, const Vec3& p0, const Vec3& n) {
  const double h0 = glm::dot(p0, n);
  for (int m = 0; m < 8; ++m) {
    const Vec3 q((m & 1) ? box.hi.x : box.lo.x, (m & 2) ? box.hi.y : box.lo.y, (m & 4) ? box.hi.z : box.lo.z);
    if (glm::dot(q, n) > h0 + 1e-12 * (std::abs(h0) + 1)) return true;
  }
  return false;
}

constexpr size_t kMaxElements = 20'000'000;
/// Two endpoints, one of them a cluster, are linked only if the gap between their bounding boxes
/// is more than this times the larger cluster's box diagonal (Barnes-Hut opening, theta = 1);
/// otherwise the larger cluster is opened.
constexpr double kClusterOpening = 1.0;
} // namespace

Vec3 RadiositySolver::samplePoint(int32_t ref, double s1, double s2, Vec3& n, int& patch) const {
  if (isClusterRef(ref)) {
    // In proportion to area: a patch by its share, then a point in it.
    const int j = sol_.clusters_.samplePatch(clusterOfRef(ref), s1);
    const Element& e = sol_.elements_[size_t(j)];
    n = e.normal;
    patch = j;
    return e.poly.sampleUniform(s1, s2);
  }
  const Element& e = sol_.elements_[size_t(ref)];
  n = e.normal;
  patch = e.patch;
  return e.poly.sampleUniform(s1, s2);
}

void RadiositySolver::countExposure(int px, int py, bool visible) const {
  if (exposurePairs_.empty()) return;
  exposurePairs_[size_t(px)].fetch_add(1, std::memory_order_relaxed);
  exposurePairs_[size_t(py)].fetch_add(1, std::memory_order_relaxed);
  if (visible) {
    exposureSeen_[size_t(px)].fetch_add(1, std::memory_order_relaxed);
    exposureSeen_[size_t(py)].fetch_add(1, std::memory_order_relaxed);
  }
}

Bounds RadiositySolver::endpointBox(int32_t ref) const {
  return isClusterRef(ref) ? sol_.clusters_.node(clusterOfRef(ref)).box : polyBounds(sol_.elements_[size_t(ref)].poly);
}

// A link with a cluster at one end or both: k x k stratified pairs, x on the receiver and y on
// the source, each in proportion to area over the endpoint, give the unbiased estimate
//   F = A_s / (pi N) sum G(x, y),  G = cos_x cos_y / r^2,
// of (1 / A_r) sum_i A_i sum_j F(i -> j) over the receiver's patches i (or its one element) and
// the source's j, and vis = sum G v / sum G as for two elements.
void RadiositySolver::evaluateClusterLink(Link& l) const {
  // A bound from the projected areas seen from the endpoints' centres.
  {
    const Vec3 xc = sol_.sourceCentroid(l.receiver), cc = sol_.sourceCentroid(l.source);
    const Vec3 d = cc - xc;
    const double d2 = glm::dot(d, d);
    double fe = 0;
    if (d2 > 0) {
      const Vec3 w = d / std::sqrt(d2);
      // (An element receiver's cosine itself, not its projected area over its area.)
      const double cr = l.toCluster() ? sol_.endpointProjectedArea(l.receiver, w) / sol_.endpointArea(l.receiver)
                                      : std::max(0.0, glm::dot(w, sol_.elements_[size_t(l.receiver)].normal));
      const double ps = sol_.endpointProjectedArea(l.source, -w);
      fe = cr * ps / (kPi * d2);
    }
    l.Fspread = static_cast<float>(std::min(fe, 1.0));
  }
  int px = -1, py = -1;
  const PairTally t = castPairs(
      l, opt_.seed, opt_.visRays, *sol_.rays_,
      [&](double s1, double s2, Vec3& n) { return samplePoint(l.receiver, s1, s2, n, px); },
      [&](double s1, double s2, Vec3& n) { return samplePoint(l.source, s1, s2, n, py); },
      [&](bool v) { countExposure(px, py, v); });
  l.rays = static_cast<uint8_t>(t.contrib);
  const double F = sol_.endpointArea(l.source) * t.g / (kPi * t.pairs);
  l.F = std::isfinite(F) && F < std::numeric_limits<float>::max() ? float(F) : 0.f;
  l.vis = t.g > 0 ? static_cast<float>(t.gVisible / t.g) : 0.0f;
  // Never 'full' (no shaft proves a cluster's inside empty) and never 'occluded': 16 blocked
  // rays say little about a cluster, and an occluded link is never refined. A partial link
  // whose rays were all blocked carries nothing but stays refinable by its F (or its bound).
  l.cls = VisClass::Partial;
}

bool RadiositySolver::mayLink(int32_t r, int32_t s) const {
  if (isClusterRef(r)) {
    // Disjoint from the source (the hierarchy walks keep them so). An element source must have
    // some of the cluster in front of it.
    if (isClusterRef(s)) return true;
    const Element& e = sol_.elements_[size_t(s)];
    return boxInFront(sol_.clusters_.node(clusterOfRef(r)).box, e.poly.v[0], e.normal);
  }
  const Element& re = sol_.elements_[size_t(r)];
  if (!isClusterRef(s)) {
    const Element& e = sol_.elements_[size_t(s)];
    return e.patch != re.patch && mayFaceEachOther(re.poly, re.normal, e.poly, e.normal);
  }
  if (sol_.clusters_.contains(clusterOfRef(s), re.patch)) return true;  // opened, not linked
  return boxInFront(sol_.clusters_.node(clusterOfRef(s)).box, re.poly.v[0], re.normal);
}

// The dual walk of the cluster tree (after Gray and Moore's dual-tree recursion): a pair of
// disjoint endpoints is linked when their boxes are far apart for their size, else the larger
// one is opened; a cluster paired with itself opens into all pairs of its children. The links
// made on the way partition the pairs of distinct patches, so each patch's links and its cluster
// ancestors' links see every other patch exactly once.
void RadiositySolver::linkPair(int32_t r, int32_t s, std::vector<Link>& out) const {
  const ClusterTree& tree = sol_.clusters_;
  if (r == s) {
    if (!isClusterRef(r)) return;
    const ClusterNode& nd = tree.node(clusterOfRef(r));
    for (int a : nd.child)
      for (int b : nd.child) linkPair(childRef(a), childRef(b), out);
    return;
  }
  if (!mayLink(r, s)) return;
  if (!isClusterRef(r) && !isClusterRef(s)) { out.push_back(Link::candidate(r, s)); return; }
  // Only a cluster's size counts: an element (a large wall beside small furniture) is left to
  // the refinement, which splits it where its links carry too much; counting it would open every
  // cluster near it down to its patches.
  const Bounds br = endpointBox(r), bs = endpointBox(s);
  const double dr = isClusterRef(r) ? br.diagonal() : 0.0, ds = isClusterRef(s) ? bs.diagonal() : 0.0;
  if (boxGap(br, bs) > kClusterOpening * std::max(dr, ds)) { out.push_back(Link::candidate(r, s)); return; }
  const bool openR = isClusterRef(r) && (dr >= ds || !isClusterRef(s));
  if (openR) {
    for (int a : tree.node(clusterOfRef(r)).child) linkPair(childRef(a), s, out);
  } else {
    for (int b : tree.node(clusterOfRef(s)).child) linkPair(r, childRef(b), out);
  }
}

void RadiositySolver::evaluateLink(Link& l) const {
  if (l.fromCluster() || l.toCluster()) { evaluateClusterLink(l); return; }
  const Element& r = sol_.elements_[l.receiver];
  const Element& s = sol_.elements_[l.source];
  double fmin, fmax;
  l.F = formFactorPolygonPolygon(r.poly, s.poly, nearFieldOrder(r.poly, s.poly, opt_.quadOrder), fmin, fmax);
  l.Fspread = static_cast<float>(fmax - fmin);
  if (!(l.F > 0)) { l.F = 0; l.vis = 0; l.cls = VisClass::Occluded; l.rays = 0; return; }
  if (l.cls == VisClass::Full && l.rays == 0) { l.vis = 1; return; }  // inherited from parent
  const PairTally t = castPairs(
      l, opt_.seed, opt_.visRays, *sol_.rays_,
      [&](double s1, double s2, Vec3& n) { n = r.normal; return r.poly.sampleUniform(s1, s2); },
      [&](double s1, double s2, Vec3& n) { n = s.normal; return s.poly.sampleUniform(s1, s2); },
      [&](bool v) { countExposure(r.patch, s.patch, v); });
  const double wsum = t.g, wvis = t.gVisible;
  const int contrib = t.contrib, seen = t.seen;
  l.rays = static_cast<uint8_t>(contrib);
  if (contrib == 0) {
    // The random pairs all missed the mutually visible part: fall back to the centroids.
    Vec3 x = r.poly.centroid(), y = s.poly.centroid();
    bool v = sol_.rays_->visible(x, r.normal, y, s.normal);
    l.rays = 1;
    // One ray says little: the pair stays 'partial' (refinable, re-tested) either way.
    l.vis = v ? 1.0f : 0.0f;
    l.cls = VisClass::Partial;
    return;
  }
  l.vis = static_cast<float>(wvis / wsum);
  // 'Full' is a guarantee the final gather relies on (method D casts no ray): every ray must
  // have passed AND the shaft between the two elements must be provably empty.
  if (seen == contrib)
    l.cls = shaft_->clear(r.poly, r.patch, s.poly, s.patch) ? VisClass::Full : VisClass::Partial;
  else
    l.cls = seen == 0 ? VisClass::Occluded : VisClass::Partial;
}

void RadiositySolver::evaluate(std::vector<Link>& links) {
  stats_.formFactors += links.size();
  const size_t grain = 256;
  // In blocks, with the progress callback (and so an abort) between them, from this thread: a
  // refinement pass can evaluate millions of links. Each link's result depends on it alone.
  const size_t block = size_t(grain) * 256;
  for (size_t b0 = 0; b0 < links.size(); b0 += block) {
    const size_t b1 = std::min(links.size(), b0 + block);
    const size_t nchunks = (b1 - b0 + grain - 1) / grain;
    tbb::parallel_for(size_t(0), nchunks, [&](size_t c) {
      size_t b = b0 + c * grain, e = std::min(b1, b + grain);
      for (size_t i = b; i < e; ++i) evaluateLink(links[i]);
    });
    if (b1 < links.size() && !report(lastFraction_, lastPhase_)) throw Error("radiosity: aborted", ErrorKind::Aborted);
  }
  for (const Link& l : links) stats_.shadowRays += l.rays;
}

namespace {
// A link worth keeping: some form factor, or (a cluster source whose samples all missed) a
// positive bound that keeps it refinable.
bool carries(const Link& l) { return l.F > 0 || ((l.fromCluster() || l.toCluster()) && l.Fspread > 0); }
}  // namespace

// What multiplies pi * L_source * A_receiver in an element link's error estimate (Radiosity.h,
// RadiosityOptions::Oracle).
double RadiositySolver::oracleFactor(const Link& l, const Element& r) const {
  using O = RadiosityOptions::Oracle;
  if (l.cls == VisClass::Occluded) {
    // All n of its rays were blocked, which bounds its visible share only loosely: Laplace's
    // rule of succession puts it at 1/(n + 2) on average, so it is refined as a link of that
    // visibility (RadiosityOptions::refineOccluded), though it carries nothing.
    const double bound = l.F / (double(l.rays) + 2);
    return opt_.oracle == O::Error ? r.rho.maxc() * bound : bound;
  }
  switch (opt_.oracle) {
    case O::BFA: return l.F;
    case O::Spread: return l.cls == VisClass::Full ? double(l.Fspread) : l.F;
    case O::Error: {
      // A partly visible receiver's point kernel runs from about 0 (in shadow) to the unoccluded
      // one: it deviates from its mean F*vis by at least F*max(vis, 1 - vis).
      const double v = std::clamp(double(l.vis), 0.0, 1.0);
      const double dK = l.cls == VisClass::Full ? double(l.Fspread)
                                                : std::max(double(l.Fspread), l.F * std::max(v, 1 - v));
      return r.rho.maxc() * dK;
    }
  }
  return l.F;
}

void RadiositySolver::buildInitialLinks() {
  const int n = static_cast<int>(mesh_.patches.size());
  sol_.links_.clear();
  std::vector<Link> cand;
  auto keep = [&](std::vector<Link>& links) {
    for (auto& l : links) {
      if (!carries(l)) { stats_.linksZeroDropped++; continue; }
      sol_.links_.push_back(l);
    }
  };
  if (!sol_.clusters_.empty()) {
    // The dual walk (no rays; O(n) links), then the candidates evaluated in blocks, with
    // progress between them.
    linkPair(clusterRef(0), clusterRef(0), cand);
    checkMemory(cand.size(), "initial linking");
    const size_t block = 1 << 16;
    std::vector<Link> part;
    for (size_t b0 = 0; b0 < cand.size(); b0 += block) {
      part.assign(cand.begin() + std::ptrdiff_t(b0), cand.begin() + std::ptrdiff_t(std::min(cand.size(), b0 + block)));
      evaluate(part);
      keep(part);
      if (!report(0.5 * double(b0 + part.size()) / double(cand.size()), "initial links"))
        throw Error("radiosity: aborted", ErrorKind::Aborted);
    }
    return;
  }
  // Every ordered pair of mutually facing patches, evaluated in blocks of receivers: the peak
  // memory is one block's candidates, and progress (and abort) is reported between blocks
  // from the calling thread. The order, hence the result, does not depend on the block size.
  const size_t blockPairs = 1 << 16;
  int i = 0;
  while (i < n) {
    cand.clear();
    for (; i < n && cand.size() < blockPairs; ++i) {
      for (int j = 0; j < n; ++j) {
        if (i == j) continue;
        const Element& a = sol_.elements_[i];
        const Element& b = sol_.elements_[j];
        if (!mayFaceEachOther(a.poly, a.normal, b.poly, b.normal)) continue;
        cand.push_back(Link::candidate(i, j));
      }
    }
    checkMemory(sol_.links_.size() + cand.size(), "initial linking");
    evaluate(cand);
    keep(cand);
    if (!report(0.5 * double(i) / n, "initial links")) throw Error("radiosity: aborted", ErrorKind::Aborted);
  }
}

void RadiositySolver::checkMemory(size_t links, const char* phase) const {
  const double bytes = double(links) * sizeof(Link) + double(sol_.elements_.size()) * sizeof(Element);
  if (!(bytes > memoryBudget_)) return;
  char msg[512];
  std::snprintf(msg, sizeof msg,
                "radiosity: %s would take %.3g GiB for its links and elements (%zu links, %zu elements), past "
                "the memory limit of %.3g GiB (--memory-limit; the default is three quarters of this machine's "
                "memory); raise --eps or --min-area, or the limit",
                phase, bytes / double(1ull << 30), links, sol_.elements_.size(), memoryBudget_ / double(1ull << 30));
  throw Error(msg, ErrorKind::IO);
}

void RadiositySolver::subdivide(int e) {
  if (sol_.elements_[e].firstChild >= 0) return;
  if (sol_.elements_.size() + 4 > kMaxElements)
    throw Error("radiosity: more than " + std::to_string(kMaxElements) +
                " elements; raise eps or the minimum area");
  const Element parent = sol_.elements_[e];  // copy: push_back may reallocate
  const Polygon& p = parent.poly;
  Polygon c[4];
  if (p.n == 4) {
    auto at = [&](double u, double v) {
      return (1 - u) * (1 - v) * p.v[0] + u * (1 - v) * p.v[1] + u * v * p.v[2] + (1 - u) * v * p.v[3];
    };
    const double us[2] = {0, 0.5};
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i) {
        double u0 = us[i], v0 = us[j];
        Polygon& q = c[j * 2 + i];
        q.n = 4;
        q.v = {at(u0, v0), at(u0 + 0.5, v0), at(u0 + 0.5, v0 + 0.5), at(u0, v0 + 0.5)};
      }
  } else {
    Vec3 m01 = 0.5 * (p.v[0] + p.v[1]), m12 = 0.5 * (p.v[1] + p.v[2]), m20 = 0.5 * (p.v[2] + p.v[0]);
    Vec3 tris[4][3] = {{p.v[0], m01, m20}, {m01, p.v[1], m12}, {m20, m12, p.v[2]}, {m01, m12, m20}};
    for (int k = 0; k < 4; ++k) {
      c[k].n = 3;
      c[k].v[0] = tris[k][0]; c[k].v[1] = tris[k][1]; c[k].v[2] = tris[k][2];
    }
  }
  const int first = static_cast<int>(sol_.elements_.size());
  for (int k = 0; k < 4; ++k) {
    Element ch;
    ch.poly = c[k];
    ch.normal = parent.normal;
    ch.area = c[k].area();
    ch.patch = parent.patch;
    ch.parent = e;
    ch.level = parent.level + 1;
    ch.rho = parent.rho;
    ch.Le = parent.Le;
    ch.L = parent.L;
    sol_.elements_.push_back(ch);
  }
  sol_.elements_[e].firstChild = first;
}

// A link with a cluster at one end or both. The bound uses the source's brightest patch, since
// the link spreads a cluster's mean over it (a lamp in a cluster of ceiling tiles would lose its
// distribution). The larger endpoint by area is split: a cluster into its two children
// (clusters or patches), an element into its four quarters while they stay above the minimum
// area.
bool RadiositySolver::refineClusterLink(const Link& l, std::vector<Link>& pending, bool& changed) {
  const double Ar = sol_.endpointArea(l.receiver), As = sol_.endpointArea(l.source);
  // Oracle::Error weighs by what the receiver reflects (a cluster's patches: up to all of it).
  const double rhoR = opt_.oracle == RadiosityOptions::Oracle::Error && !l.toCluster()
                          ? sol_.elements_[size_t(l.receiver)].rho.maxc() : 1.0;
  const double f = kPi * rhoR * std::max(double(l.F), double(l.Fspread)) * Ar;
  // The bound on the transport: the source's brightest patch, as for any link.
  const int c = l.fromCluster() ? clusterOfRef(l.source) : -1;
  const double Lmax = c >= 0 ? sol_.clusterMaxRadiance(c) : sol_.elements_[size_t(l.source)].L.maxc();
  double oracle = f * Lmax;
  if (l.vis < 1) {
    if (opt_.clusterOracle == RadiosityOptions::ClusterOracle::Max) {
      oracle *= opt_.partialRefine;
    } else {
      // partialRefine - 1 times what visibility can make of it: the deviation of a source
      // cluster's radiance from its mean (a mean weighted by exposure to the whole scene, not to
      // this receiver, is off by at most that), and all of the light for a receiver cluster
      // (spread over its patches by orientation, hidden ones too).
      const double Lmean = c >= 0 ? sol_.clusterMeanRadiance(c) : Lmax;
      const double dev = c >= 0 ? sol_.clusterRadianceDeviation(c) : 0.0;
      oracle += f * (opt_.partialRefine - 1) * (dev + (l.toCluster() ? Lmean : 0.0));
    }
  }
  if (!(oracle > threshold_)) return true;
  const bool rOk = l.toCluster() || Ar * 0.25 >= minArea_, sOk = l.fromCluster() || As * 0.25 >= minArea_;
  if (!rOk && !sOk) return true;
  changed = true;
  ++splits_;
  const bool splitR = rOk && (Ar > As || !sOk);
  const int32_t x = splitR ? l.receiver : l.source;
  int32_t ch[4];
  int nch = 0;
  if (isClusterRef(x)) {
    for (int k : sol_.clusters_.node(clusterOfRef(x)).child) ch[nch++] = childRef(k);
  } else {
    subdivide(x);
    for (int k = 0; k < 4; ++k) ch[nch++] = sol_.elements_[size_t(x)].firstChild + k;
  }
  for (int k = 0; k < nch; ++k) {
    const int32_t r = splitR ? ch[k] : l.receiver, s = splitR ? l.source : ch[k];
    if (mayLink(r, s)) pending.push_back(Link::candidate(r, s));
  }
  return false;
}

void RadiositySolver::refinePass(bool& changed) {
  changed = false;
  splits_ = 0;
  if (sol_.clustered()) sol_.updateClusterDeviation();
  // Whether link l stays as it is; if it is split, its sub-pairs go to `pending`.
  auto visit = [&](const Link& l, std::vector<Link>& pending) {
    if (!carries(l)) { stats_.linksZeroDropped++; return false; }
    // Occluded links carry nothing in the solver but stay in the store: the final gather
    // keeps a small defensive probability for them (16 rays may miss a gap). With
    // refineOccluded they are refined as the others are, by a bound on what they may carry,
    // and their sub-pairs tested again.
    if (l.cls == VisClass::Occluded && opt_.refineOccluded == RadiosityOptions::RefineOccluded::Off) return true;
    if (l.fromCluster() || l.toCluster()) return refineClusterLink(l, pending, changed);
    const Element& r = sol_.elements_[l.receiver];
    const Element& s = sol_.elements_[l.source];
    const double oracle = kPi * s.L.maxc() * oracleFactor(l, r) * r.area;
    int split = -1;
    if (oracle > threshold_) {
      const bool rOk = r.area * 0.25 >= minArea_, sOk = s.area * 0.25 >= minArea_;
      if (rOk && (r.area >= s.area || !sOk)) split = l.receiver;
      else if (sOk) split = l.source;
    }
    if (split < 0) return true;
    subdivide(split);  // (r and s are not used past here: it may move the elements)
    changed = true;
    ++splits_;
    const int first = sol_.elements_[split].firstChild;
    for (int k = 0; k < 4; ++k) {
      Link c;
      c.receiver = split == l.receiver ? first + k : l.receiver;
      c.source = split == l.source ? first + k : l.source;
      // A pair found fully visible stays so for its sub-pairs; others are tested again.
      c.cls = l.cls == VisClass::Full ? VisClass::Full : VisClass::Partial;
      c.rays = 0;
      pending.push_back(c);
    }
    return false;
  };
  // The store's own links are kept in place (a pass that splits little then needs no second
  // copy of the store, which used to set the solve's peak memory); the sub-pairs, evaluated,
  // are visited in turn, and those kept are appended in the order they were kept, as before.
  std::vector<Link>& store = sol_.links_;
  std::vector<Link> work, pending, extra;
  size_t w = 0;
  for (size_t i = 0; i < store.size(); ++i) {
    const Link l = store[i];
    if (visit(l, work)) store[w++] = l;
  }
  store.resize(w);
  auto progress = [&] {
    const double kept = double(store.size() + extra.size());
    if (!report(0.5 + 0.5 * std::min(1.0, kept / (kept + double(work.size()) + 1)), "refine"))
      throw Error("radiosity: aborted", ErrorKind::Aborted);
  };
  checkMemory(store.size() + work.size(), "refinement");
  evaluate(work);
  progress();
  while (!work.empty()) {
    pending.clear();
    for (const Link& l : work)
      if (visit(l, pending)) extra.push_back(l);
    checkMemory(store.size() + extra.size() + work.size() + pending.size(), "refinement");
    evaluate(pending);
    work.swap(pending);
    progress();
  }
  // Room for the next passes, which split less, so that they append without a copy (room
  // never written is not resident: it costs address space, not memory).
  if (store.size() + extra.size() > store.capacity())
    store.reserve(size_t(double(store.size() + extra.size()) * 1.5) + 1024);
  store.insert(store.end(), extra.begin(), extra.end());
}

} // namespace rg
