#include "gather/GatherKernel.h"
#include "radiosity/Solution.h"
#include "geometry/RayScene.h"

#include <algorithm>
#include <cmath>

namespace rg {

double planeDistance(const Vec3& x, const Vec3& d, const Polygon& p, const Vec3& np) {
  double den = glm::dot(d, np);
  if (!(den < 0)) return 0;
  return glm::dot(p.v[0] - x, np) / den;
}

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

// Parameters of y in patch p: barycentric (b1, b2) for a triangle, bilinear (u, v) for a
// quad (Newton's method in the patch's plane from its precomputed 2D corners; one step for a
// parallelogram).
struct GatherKernel::PatchFrame {
  Vec3 o, t, b;
  glm::dvec2 q1, q2, q3;
  double det = 0;  // triangles and parallelograms: the 2x2 determinant of (q1, q3 or q2)
  bool tri = false, parallelogram = false;
};

GatherKernel::GatherKernel(const RadiositySolution& s, double occludedWeight) : s_(s), occludedWeight_(occludedWeight) {
  const auto& el = s_.elements();
  buildPatchFrames();
  sampling_.resize(el.size());
  for (size_t i = 0; i < el.size(); ++i) {
    const Polygon& p = el[i].poly;
    if (p.n == 4) {
      double a1 = triArea(p.v[0], p.v[1], p.v[2]), a2 = triArea(p.v[0], p.v[2], p.v[3]);
      sampling_[i].firstTriangle = a1 + a2 > 0 ? a1 / (a1 + a2) : 0.5;
    }
    if (!el[i].isLeaf()) {
      double acc = 0;
      for (int k = 0; k < 3; ++k) {
        acc += el[el[i].firstChild + k].area;
        sampling_[i].childCdf[k] = el[i].area > 0 ? acc / el[i].area : (k + 1) / 4.0;
      }
    }
  }
  tables_.resize(el.size());
  tableOnce_.reset(new std::once_flag[el.size()]);
}

GatherKernel::~GatherKernel() = default;

const std::vector<Element>& GatherKernel::elements() const { return s_.elements(); }
const RayScene& GatherKernel::rayScene() const { return s_.rayScene(); }
int GatherKernel::patches() const { return s_.patches(); }

const LinkTable& GatherKernel::table(int leaf) const {
  std::call_once(tableOnce_[leaf], [&] {
    auto t = std::make_unique<LinkTable>();
    const auto& el = s_.elements();
    std::vector<double> w[4];
    for (int a = leaf; a >= 0; a = el[a].parent) {
      auto [b, e] = s_.linksOf(a);
      for (const Link* l = b; l != e; ++l) {
        // P_j ~ F_pj * vis_pj * L_j (paper eq. 7, with the link's visibility); links found
        // occluded keep a small defensive weight, so the estimator stays unbiased.
        const double vw = l->vis > 0 ? double(l->vis) : occludedWeight_;
        const RGB& L = el[l->source].L;
        double sum = 0;
        for (int c = 0; c < 3; ++c) {
          double wc = l->F * vw * L[c];
          w[c].push_back(wc);
          sum += wc;
        }
        w[3].push_back(sum);
        t->entries.push_back({l->source, l->cls == VisClass::Full ? 1 : 0, {0, 0, 0, 0}});
      }
    }
    const size_t n = t->entries.size();
    for (int c = 0; c < 4; ++c) t->cells[c].assign(n, LinkTable::Cell{1.0, 0});
    for (int c = 0; c < 4; ++c) {
      AliasTable at(w[c]);
      t->empty[c] = at.empty();
      if (c < 3) t->P[c] = at.totalWeight();
      if (at.empty()) continue;
      for (size_t i = 0; i < n; ++i) {
        t->entries[i].pmf[c] = at.pmf(int(i));
        t->cells[c][i].keep = at.keepProbability(int(i));
        t->cells[c][i].alias = at.aliasOf(int(i));
      }
    }
    tablesBuilt_.fetch_add(1, std::memory_order_relaxed);
    tableBytes_.fetch_add(n * (sizeof(LinkTable::Entry) + 4 * sizeof(LinkTable::Cell)), std::memory_order_relaxed);
    tables_[leaf] = std::move(t);
  });
  return *tables_[leaf];
}

void GatherKernel::buildPatchFrames() {
  const auto& el = s_.elements();
  frames_.resize(s_.patches());
  for (int p = 0; p < s_.patches(); ++p) {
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

void GatherKernel::patchParams(int p, const Vec3& y, double& a, double& b) const {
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
int GatherKernel::locateLeaf(int e, const Vec3& y) const {
  const auto& el = s_.elements();
  if (el[e].isLeaf()) return e;
  // Descend from the patch (y inside e is inside its patch, and the patch's parameters of y
  // map exactly down the tree), so only patches need a precomputed frame.
  e = el[e].patch;
  double a, b;
  patchParams(e, y, a, b);
  if (el[e].poly.n == 4) {
    a = std::clamp(a, 0.0, 1.0);
    b = std::clamp(b, 0.0, 1.0);
    while (!el[e].isLeaf()) {
      const int i = a >= 0.5, j = b >= 0.5;
      e = el[e].firstChild + 2 * j + i;
      a = 2 * a - i;
      b = 2 * b - j;
    }
  } else {
    while (!el[e].isLeaf()) {
      const double b0 = 1 - a - b;
      int k;
      double na, nb;
      if (b0 >= 0.5) { k = 0; na = 2 * a; nb = 2 * b; }
      else if (a >= 0.5) { k = 1; na = 2 * a - 1; nb = 2 * b; }
      else if (b >= 0.5) { k = 2; na = 2 * a; nb = 2 * b - 1; }
      else { k = 3; na = 2 * (a + b) - 1; nb = 1 - 2 * a; }
      e = el[e].firstChild + k;
      a = na;
      b = nb;
    }
  }
  return e;
}

int GatherKernel::areaLeaf(int source, double& u0) const {
  const auto& el = s_.elements();
  int leaf = source;
  while (!el[leaf].isLeaf()) {
    const auto& cdf = sampling_[leaf].childCdf;  // one cache line instead of four elements
    int k = 0;
    while (k < 3 && u0 >= cdf[k]) ++k;
    const double lo = k ? cdf[k - 1] : 0.0, hi = k < 3 ? cdf[k] : 1.0;
    u0 = std::min((u0 - lo) / (hi - lo), 0x1.fffffffffffffp-1);
    leaf = el[leaf].firstChild + k;
  }
  return leaf;
}

RGB GatherKernel::analyticTerm(const Vec3& x, const Vec3& n, int j) const {
  const auto& el = s_.elements();
  if (el[j].isLeaf()) return el[j].L * projectedSolidAngle(x, n, el[j].poly);
  RGB sum(0.0);
  for (int k = 0; k < 4; ++k) sum += analyticTerm(x, n, el[j].firstChild + k);
  return sum;
}

RGB GatherKernel::analyticIrradiance(const Vec3& x, int leaf) const {
  const LinkTable& t = table(leaf);
  const Vec3& n = s_.elements()[leaf].normal;
  RGB sum(0.0);
  for (const auto& e : t.entries) sum += analyticTerm(x, n, e.source);
  return sum;
}

RGB GatherKernel::sampleTerm(const Vec3& x, int j, const Vec3& dir, double& t) const {
  const Element& e = s_.elements()[j];
  t = planeDistance(x, dir, e.poly, e.normal);
  if (!(t > 0)) return RGB(0.0);
  return s_.elements()[locateLeaf(j, x + t * dir)].L;
}

void GatherKernel::flushShadows(ShadowBatch& b) const {
  if (b.n == 0) return;
  bool blocked[16];
  s_.rayScene().occluded16(b.o, b.d, b.tmax, b.n, blocked);
  for (int k = 0; k < b.n; ++k)
    if (!blocked[k]) b.accum += b.value[k];
  b.n = 0;
}

RGB GatherKernel::shadowed(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, const RGB& value,
                           SampleContext& c) const {
  const RayScene& rs = s_.rayScene();
  Vec3 o, d;
  double tmax;
  if (!rs.shadowSegment(x, nx, y, ny, o, d, tmax)) return value;
  ++c.rays.shadow;
  ShadowBatch* batch = c.batch;
  if (!batch) return rs.occluded(o, d, tmax) ? RGB(0.0) : value;
  batch->o[batch->n] = o;
  batch->d[batch->n] = d;
  batch->tmax[batch->n] = tmax;
  batch->value[batch->n] = value;
  if (++batch->n == 16) flushShadows(*batch);
  return RGB(0.0);
}

RGB GatherKernel::cosineGather(const GatherPoint& p, SampleContext& c, bool minusEmission) const {
  const auto& el = s_.elements();
  const RayScene& rs = s_.rayScene();
  Vec3 t, b;
  makeFrame(p.n, t, b);
  Vec3 l = sampleCosineHemisphere(c.u[0], c.u[1]);
  Vec3 d = glm::normalize(l.x * t + l.y * b + l.z * p.n);
  ++c.rays.hemisphere;
  auto h = rs.intersect(rs.spawn(p.x, p.n, d), d);
  if (h.prim < 0) return RGB(0.0);
  const Element& hp = el[h.prim];
  if (glm::dot(d, hp.normal) >= 0) return RGB(0.0);  // back side: one-sided surfaces
  const Element& q = el[locateLeaf(h.prim, h.p)];
  RGB L = minusEmission ? q.L - q.Le : q.L;
  return L * kPi;  // pdf cos/pi: the estimate of integral L cos dw is pi L
}

const SolidAngleSampler& GatherKernel::solidAngleSampler(const Vec3& x, int source, SampleContext& c,
                                                         SolidAngleSampler& local) const {
  const Polygon& poly = s_.elements()[source].poly;
  if (!c.cache) {
    local = SolidAngleSampler(x, poly);
    return local;
  }
  const int slot = source % HitCache::kSlots;
  if (c.cache->saKey[slot] != source) {
    c.cache->sa[slot] = SolidAngleSampler(x, poly);
    c.cache->saKey[slot] = source;
  }
  return c.cache->sa[slot];
}

const CosineBoxSampler& GatherKernel::cosineBoxSampler(const Vec3& x, const Vec3& n, int source, SampleContext& c,
                                                       CosineBoxSampler& local, double& psa) const {
  const Polygon& poly = s_.elements()[source].poly;
  if (!c.cache) {
    local = CosineBoxSampler(x, n, poly);
    psa = -1;  // computed on demand
    return local;
  }
  const int slot = source % HitCache::kSlots;
  if (c.cache->cbKey[slot] != source) {
    c.cache->cb[slot] = CosineBoxSampler(x, n, poly);
    c.cache->cbPsa[slot] = c.cache->cb[slot].valid() ? c.cache->cb[slot].polygonProjectedSolidAngle() : 0.0;
    c.cache->cbKey[slot] = source;
  }
  psa = c.cache->cbPsa[slot];
  return c.cache->cb[slot];
}

} // namespace rg
