#include "gather/GatherKernel.h"
#include "radiosity/Solution.h"
#include "geometry/RayScene.h"

#include "Error.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <tbb/parallel_for.h>

namespace rg {

double planeDistance(const Vec3& x, const Vec3& d, const Polygon& p, const Vec3& np) {
  double den = glm::dot(d, np);
  if (!(den < 0)) return 0;
  return glm::dot(p.v[0] - x, np) / den;
}



GatherKernel::GatherKernel(const RadiositySolution& s, double occludedWeight, bool indirect, int controlTerms)
    : s_(s), occludedWeight_(occludedWeight), indirect_(indirect), controlTerms_(controlTerms) {
  const auto& el = s_.elements();
  sampling_.resize(el.size());
  indirectL_.resize(el.size());
  for (size_t i = 0; i < el.size(); ++i) {
    indirectL_[i] = el[i].L - el[i].Le;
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
  const ClusterTree& tree = s_.clusters();
  if (!tree.empty()) {
    const auto& order = tree.order();
    clusterCum_.assign(order.size() + 1, 0.0);
    clusterCumAll_.assign(order.size() + 1, 0.0);
    for (size_t i = 0; i < order.size(); ++i) {
      const Element& e = el[size_t(order[i])];
      const RGB w = indirect_ ? e.L - e.Le : e.L;
      clusterCum_[i + 1] = clusterCum_[i] + e.area * std::max(0.0, w.sum());
      clusterCumAll_[i + 1] = clusterCumAll_[i] + e.area * std::max(0.0, e.L.sum());
    }
  }
}

std::vector<std::array<RGB, 4>> GatherKernel::cornerRadiance(bool indirect) const {
  const auto& el = s_.elements();
  const double q = 1e-9 * std::max(s_.rayScene().bounds().diagonal(), 1e-300);
  struct Key {
    int64_t x, y, z;
    int face;
    bool operator==(const Key& o) const { return x == o.x && y == o.y && z == o.z && face == o.face; }
  };
  struct Hash {
    size_t operator()(const Key& k) const {
      uint64_t h = hashCombine(uint64_t(k.x), uint64_t(k.y));
      return size_t(hashCombine(hashCombine(h, uint64_t(k.z)), uint64_t(k.face)));
    }
  };
  auto key = [&](const Vec3& v, int face) {
    return Key{int64_t(std::llround(v.x / q)), int64_t(std::llround(v.y / q)), int64_t(std::llround(v.z / q)), face};
  };
  auto value = [&](size_t i) { return indirect ? el[i].L - el[i].Le : el[i].L; };
  std::unordered_map<Key, std::pair<RGB, double>, Hash> acc;
  // Patches of one input face share vertices; the mesh tells which face a patch came from.
  std::vector<int> srcFace(el.size());
  for (size_t i = 0; i < el.size(); ++i) srcFace[i] = s_.patchSourceFace(el[i].patch);
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    for (int k = 0; k < el[i].poly.n; ++k) {
      auto& a = acc[key(el[i].poly.v[k], srcFace[i])];
      a.first += value(i) * el[i].area;
      a.second += el[i].area;
    }
  }
  std::vector<std::array<RGB, 4>> corner(el.size(), {RGB(0.0), RGB(0.0), RGB(0.0), RGB(0.0)});
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    for (int k = 0; k < el[i].poly.n; ++k) {
      const auto& a = acc[key(el[i].poly.v[k], srcFace[i])];
      corner[i][size_t(k)] = a.second > 0 ? a.first / a.second : value(i);
    }
  }
  return corner;
}

void GatherKernel::pointIrradiance(int leaf, const Vec3* x, int m, int rays, uint64_t stream, RGB* out) const {
  const auto& el = s_.elements();
  const Vec3& n = el[size_t(leaf)].normal;
  const RayScene& rs = s_.rayScene();
  for (int i = 0; i < m; ++i) out[i] = RGB(0.0);
  const int k = rays > 0 ? std::max(1, int(std::lround(std::sqrt(double(rays))))) : 0;
  for (int a = leaf; a >= 0; a = el[size_t(a)].parent) {
    const auto range = s_.linksOf(a);
    for (const Link* l = range.first; l != range.second; ++l) {
      if (!(l->vis > 0)) continue;
      if (l->fromCluster()) {
        for (int i = 0; i < m; ++i) out[i] += s_.sourceL(l->source, x[i]) * (kPi * double(l->F) * double(l->vis));
        continue;
      }
      const Element& src = el[size_t(l->source)];
      // The source's centroid and radius: from afar (8 radii) its projected solid angle is
      // A cos cos / r^2 within 1.6%, the same at every point of a leaf to far better.
      const Vec3 cs = src.poly.centroid();
      const double rad2 = src.poly.radius2About(cs);
      // A partly visible emitter: its visibility at each point from k x k rays to a jittered
      // grid on it, weighted by the kernel (the shadow edges inside the leaf are where its
      // L - Le varies most); other links keep the solver's visibility.
      const bool cast = k > 0 && l->cls == VisClass::Partial && !src.Le.isBlack();
      const FrontTest front(src.poly);
      Rng rng(hashCombine(stream, uint64_t(l - s_.links().data())), 0x9e3779b9u);
      for (int i = 0; i < m; ++i) {
        const Vec3 dc = cs - x[i];
        const double d2 = glm::dot(dc, dc);
        double psa;
        if (d2 > 64 * rad2) {
          psa = src.area * std::max(0.0, glm::dot(dc, n)) * std::max(0.0, -glm::dot(dc, src.normal)) / (d2 * d2);
        } else {
          psa = projectedSolidAngle(x[i], n, src.poly, front);
        }
        if (!(psa > 0)) continue;
        double v = l->vis;
        if (cast) {
          double gs = 0, gv = 0;
          for (int p = 0; p < k; ++p)
            for (int q = 0; q < k; ++q) {
              const Vec3 y = src.poly.sampleUniform((p + rng.uniform()) / k, (q + rng.uniform()) / k,
                                                    firstTriangle(l->source));
              const Vec3 d = y - x[i];
              const double r2 = glm::dot(d, d), cx = glm::dot(d, n), cy = -glm::dot(d, src.normal);
              if (!(cx > 0 && cy > 0 && r2 > 0)) continue;
              const double g = cx * cy / (r2 * r2);
              gs += g;
              if (rs.visible(x[i], n, y, src.normal)) gv += g;
            }
          v = gs > 0 ? gv / gs : 0.0;
        }
        out[i] += src.L * (v * psa);
      }
    }
  }
}

std::vector<std::array<RGB, 4>> GatherKernel::cornerRadianceByPointGather(uint64_t seed) const {
  const auto& el = s_.elements();
  std::vector<std::array<RGB, 4>> corner = cornerRadiance(true);
  tbb::parallel_for(size_t(0), el.size(), [&](size_t i) {
    const Element& e = el[i];
    if (!e.isLeaf() || !(e.area > 0)) return;
    // The corners drawn in by 1e-4 of the way to the centroid (a point on a neighbour's edge
    // would make Lambert's contour degenerate).
    Vec3 x[4];
    const Vec3 c = e.poly.centroid();
    for (int k = 0; k < e.poly.n; ++k) x[k] = c + (1.0 - 1e-4) * (e.poly.v[size_t(k)] - c);
    RGB P[4];
    pointIrradiance(int(i), x, e.poly.n, kCornerRays, hashCombine(hashCombine(seed, 0x243f6a8885a308d3ULL), uint64_t(i)), P);
    // Scaled to the leaf's average by the corners' mean (the fit's offset is the average
    // anyway; only the corners' differences set the gradient).
    RGB pc(0.0);
    for (int k = 0; k < e.poly.n; ++k) pc += P[k] * (1.0 / e.poly.n);
    const RGB& avg = indirectL_[i];
    for (int k = 0; k < e.poly.n; ++k)
      for (int ch = 0; ch < 3; ++ch)
        if (pc[ch] > 0 && avg[ch] > 0) corner[i][size_t(k)][ch] = avg[ch] * P[k][ch] / pc[ch];
  });
  return corner;
}

void GatherKernel::enableLinearRead(bool gatheredCorners, uint64_t seed) {
  const auto& el = s_.elements();
  const std::vector<std::array<RGB, 4>> corner =
      gatheredCorners ? cornerRadianceByPointGather(seed) : cornerRadiance(true);
  linear_.assign(el.size(), LinearRead{});
  for (size_t i = 0; i < el.size(); ++i) {
    const Element& e = el[i];
    if (!e.isLeaf() || !(e.area > 0)) continue;
    const Polygon& p = e.poly;
    LinearRead& l = linear_[i];
    l.centre = p.centroid();
    Vec3 t, b;
    makeFrame(e.normal, t, b);
    // Least squares a + g . q_k = v_k over the corners q_k (in the plane, about the centroid):
    // the normal equations of [1, qx, qy].
    double M[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
    glm::dvec2 q[4];
    for (int k = 0; k < p.n; ++k) {
      const Vec3 d = p.v[size_t(k)] - l.centre;
      q[k] = glm::dvec2(glm::dot(d, t), glm::dot(d, b));
      const double row[3] = {1.0, q[k].x, q[k].y};
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M[r][c] += row[r] * row[c];
    }
    const double det = M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
                       M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
                       M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    if (!(std::abs(det) > 1e-12 * std::pow(M[1][1] + M[2][2], 2) * M[0][0])) continue;  // degenerate
    double inv[3][3];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        const int r1 = (c + 1) % 3, r2 = (c + 2) % 3, c1 = (r + 1) % 3, c2 = (r + 2) % 3;
        inv[r][c] = (M[r1][c1] * M[r2][c2] - M[r1][c2] * M[r2][c1]) / det;
      }
    const RGB avg = indirectL_[i];
    for (int ch = 0; ch < 3; ++ch) {
      double rhs[3] = {0, 0, 0}, lo = avg[ch], hi = avg[ch];
      for (int k = 0; k < p.n; ++k) {
        const double v = corner[i][size_t(k)][ch];
        rhs[0] += v;
        rhs[1] += v * q[k].x;
        rhs[2] += v * q[k].y;
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
      const double gx = inv[1][0] * rhs[0] + inv[1][1] * rhs[1] + inv[1][2] * rhs[2];
      const double gy = inv[2][0] * rhs[0] + inv[2][1] * rhs[1] + inv[2][2] * rhs[2];
      double s = 1;
      for (int k = 0; k < p.n; ++k) {
        const double dv = gx * q[k].x + gy * q[k].y;
        if (avg[ch] + dv > hi) s = std::min(s, (hi - avg[ch]) / dv);
        if (avg[ch] + dv < lo) s = std::min(s, (lo - avg[ch]) / dv);
      }
      s = std::max(0.0, s);
      l.grad[ch] = (s * gx) * t + (s * gy) * b;
    }
  }
}

double GatherKernel::clusterPower(int c) const {
  const ClusterNode& nd = s_.clusters().node(c);
  return clusterCum_[size_t(nd.first + nd.count)] - clusterCum_[size_t(nd.first)];
}

int GatherKernel::clusterPatch(int c, double& u, double& pdf) const {
  const ClusterNode& nd = s_.clusters().node(c);
  const double lo = clusterCum_[size_t(nd.first)], P = clusterPower(c);
  pdf = 0;
  if (!(P > 0)) return -1;
  const double t = lo + u * P;
  auto b = clusterCum_.begin() + nd.first, e = clusterCum_.begin() + nd.first + nd.count;
  int i = static_cast<int>(std::upper_bound(b + 1, e + 1, t) - clusterCum_.begin()) - 1;
  i = std::clamp(i, nd.first, nd.first + nd.count - 1);
  // Patches of zero weight have an empty interval: step to one with weight.
  while (i > nd.first && !(clusterCum_[size_t(i) + 1] > clusterCum_[size_t(i)])) --i;
  while (i < nd.first + nd.count - 1 && !(clusterCum_[size_t(i) + 1] > clusterCum_[size_t(i)])) ++i;
  const double w = clusterCum_[size_t(i) + 1] - clusterCum_[size_t(i)];
  u = std::clamp((t - clusterCum_[size_t(i)]) / w, 0.0, 0x1.fffffffffffffp-1);
  pdf = w / P;
  return s_.clusters().order()[size_t(i)];
}

RGB GatherKernel::clusterChoiceRadiance(int c, const Vec3& x, const Vec3& n) const {
  RGB L = s_.clusterRadianceSeen(c, x, n);
  if (indirect_) {
    // The mean of L - Le over the cluster, by the same weights is not kept; the power ratio
    // scales the radiance to the indirect part instead (the choice weight needs no more).
    const ClusterNode& nd = s_.clusters().node(c);
    const double full = clusterCumAll_[size_t(nd.first + nd.count)] - clusterCumAll_[size_t(nd.first)];
    L = full > 0 ? L * (clusterPower(c) / full) : RGB(0.0);
  }
  const double floor = clusterPower(c) > 0 ? 0.05 * s_.clusterMaxRadiance(c) : 0.0;
  return L + RGB(floor);
}

GatherKernel::~GatherKernel() = default;

const std::vector<Element>& GatherKernel::elements() const { return s_.elements(); }
const RayScene& GatherKernel::rayScene() const { return s_.rayScene(); }
int GatherKernel::patches() const { return s_.patches(); }

namespace {
/// The least share of a cluster receiver's link that a patch's table gives it (see table()).
constexpr double kMinShare = 0.1;
}  // namespace

const LinkTable& GatherKernel::table(int leaf) const {
  std::call_once(tableOnce_[leaf], [&] {
    auto t = std::make_unique<LinkTable>();
    const auto& el = s_.elements();
    std::vector<double> w[4];
    // For the control variates only (controlTerms_ > 0): F_j, F_j vis_j (with the receiver's
    // share) and L_j - Le_j (a cluster: its choice radiance), per entry.
    const bool control = controlTerms_ > 0;
    std::vector<double> F, Fvis;
    std::vector<RGB> Lind;
    // The links of the leaf, its ancestors, and its patch's cluster ancestors: their sources
    // see every other patch exactly once.
    auto add = [&](const Link* b, const Link* e, bool toCluster) {
      for (const Link* l = b; l != e; ++l) {
        // P_j ~ F_pj * vis_pj * L_j (paper eq. 7, with the link's visibility); links found
        // occluded keep a small defensive weight, so the estimator stays unbiased. A cluster
        // receiver's F is its area average: the patch's share by orientation scales it.
        // (At least kMinShare: a patch facing away from the source's centre may still see part
        // of it, and a zero weight would never sample it.)
        const double share = toCluster ? std::max(kMinShare, s_.receiverShare(*l, el[leaf].normal)) : 1.0;
        const double vw = (l->vis > 0 ? double(l->vis) : occludedWeight_) * share;
        RGB L;
        if (l->fromCluster()) {
          L = clusterChoiceRadiance(clusterOfRef(l->source), el[leaf].poly.centroid(), el[leaf].normal);
          if (control) Lind.push_back(L);
        } else {
          L = el[l->source].L;
          if (control) Lind.push_back(el[l->source].L - el[l->source].Le);
          if (indirect_)
            for (int c = 0; c < 3; ++c) L[c] = std::max(0.0, L[c] - el[l->source].Le[c]);
        }
        double sum = 0;
        for (int c = 0; c < 3; ++c) {
          double wc = l->F * vw * L[c];
          w[c].push_back(wc);
          sum += wc;
        }
        w[3].push_back(sum);
        if (control) {
          F.push_back(l->F);
          Fvis.push_back(l->F * double(l->vis) * share);
        }
        t->entries.push_back({l->source, l->cls == VisClass::Full ? 1 : 0, {0, 0, 0, 0}, float(vw)});
      }
    };
    for (int a = leaf; a >= 0; a = el[a].parent) {
      auto [b, e] = s_.linksOf(a);
      add(b, e, false);
    }
    if (s_.clusterReceiverLinks() > 0)
      for (int c = s_.clusters().parentOfPatch(el[leaf].patch); c >= 0; c = s_.clusters().node(c).parent) {
        auto [b, e] = s_.linksOfCluster(c);
        add(b, e, true);
      }
    const size_t n = t->entries.size();
    t->bySource.reserve(n);
    for (size_t i = 0; i < n; ++i) t->bySource.emplace_back(t->entries[i].source, int32_t(i));
    std::sort(t->bySource.begin(), t->bySource.end());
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
    if (control) {
      // The control links: fully visible element sources by the indirect light they carry.
      std::vector<std::pair<double, int32_t>> by;
      for (size_t i = 0; i < n; ++i) {
        const LinkTable::Entry& e = t->entries[i];
        if (!e.full || isClusterRef(e.source)) continue;
        const Element& src = el[size_t(e.source)];
        const double wi = F[i] * (src.L - src.Le).sum();
        if (wi > 0) by.emplace_back(-wi, int32_t(i));
      }
      const size_t m = std::min(by.size(), size_t(controlTerms_));
      std::partial_sort(by.begin(), by.begin() + long(m), by.end());
      for (size_t k = 0; k < m; ++k) {
        t->control.push_back(by[k].second);
        t->entries[size_t(by[k].second)].control = 1;
      }
      // The rest's average L - Le over the directions its links carry, weighted by F vis (any
      // constant keeps the estimator unbiased; a close one makes g follow L~ - L~e over the
      // whole hemisphere, and an average stays within the range of the sources' values).
      RGB rest(0.0);
      double wRest = 0;
      for (size_t i = 0; i < n; ++i)
        if (!t->entries[i].control) {
          rest += Lind[i] * Fvis[i];
          wRest += Fvis[i];
        }
      if (wRest > 0) t->controlRest = rest * (1.0 / wRest);
    }
    tablesBuilt_.fetch_add(1, std::memory_order_relaxed);
    tableBytes_.fetch_add(n * (sizeof(LinkTable::Entry) + 4 * sizeof(LinkTable::Cell) + 2 * sizeof(int32_t)) +
                              t->control.size() * sizeof(int32_t),
                          std::memory_order_relaxed);
    tables_[leaf] = std::move(t);
  });
  return *tables_[leaf];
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

int GatherKernel::locateLeaf(int e, const Vec3& y) const { return s_.locateLeaf(e, y); }

RGB GatherKernel::analyticTerm(const Vec3& x, const Vec3& n, int j) const {
  const auto& el = s_.elements();
  if (el[j].isLeaf()) return el[j].L * projectedSolidAngle(x, n, el[j].poly);
  RGB sum(0.0);
  for (int k = 0; k < 4; ++k) sum += analyticTerm(x, n, el[j].firstChild + k);
  return sum;
}

RGB GatherKernel::controlIntegral(const GatherPoint& p, const LinkTable& tb) const {
  const auto& el = s_.elements();
  RGB sum(0.0);
  double psa = 0;
  for (int32_t i : tb.control) {
    const Element& src = el[size_t(tb.entries[size_t(i)].source)];
    const double w = projectedSolidAngle(p.x, p.n, src.poly);
    sum += (src.L - src.Le) * w;
    psa += w;
  }
  return sum + tb.controlRest * std::max(0.0, kPi - psa);
}

int GatherKernel::elementCarrier(const LinkTable& tb, int leaf) const {
  const auto& el = s_.elements();
  for (int a = leaf; a >= 0; a = el[size_t(a)].parent) {
    const int e = tb.findSource(a);
    if (e >= 0) return e;
  }
  return -1;
}

RGB GatherKernel::controlValue(const LinkTable& tb, int leaf) const {
  const int e = leaf >= 0 ? elementCarrier(tb, leaf) : -1;
  if (e < 0 || !tb.entries[size_t(e)].control) return tb.controlRest;  // also a miss, a back face, a cluster link
  const Element& src = s_.elements()[size_t(tb.entries[size_t(e)].source)];
  return src.L - src.Le;
}

RGB GatherKernel::analyticIrradiance(const Vec3& x, int leaf) const {
  const LinkTable& t = table(leaf);
  const Vec3& n = s_.elements()[leaf].normal;
  RGB sum(0.0);
  for (const auto& e : t.entries) {
    if (isClusterRef(e.source)) throw Error("analyticIrradiance: a link from a cluster has no analytic term");
    sum += analyticTerm(x, n, e.source);
  }
  return sum;
}

RGB GatherKernel::sampleTerm(const Vec3& x, int j, const Vec3& dir, double& t, bool minusEmission) const {
  const Element& e = s_.elements()[j];
  t = planeDistance(x, dir, e.poly, e.normal);
  if (!(t > 0)) return RGB(0.0);
  const Element& leaf = s_.elements()[locateLeaf(j, x + t * dir)];
  return minusEmission ? leaf.L - leaf.Le : leaf.L;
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

bool GatherKernel::castCosine(const GatherPoint& p, double u1, double u2, SampleContext& c, CosineHit& h) const {
  const RayScene& rs = s_.rayScene();
  Vec3 t, b;
  makeFrame(p.n, t, b);
  Vec3 l = sampleCosineHemisphere(u1, u2);
  h.d = glm::normalize(l.x * t + l.y * b + l.z * p.n);
  ++c.rays.hemisphere;
  auto hit = rs.intersect(rs.spawn(p.x, p.n, h.d), h.d);
  h.prim = hit.prim;
  h.y = hit.p;
  if (h.prim < 0) return false;
  return glm::dot(h.d, s_.elements()[h.prim].normal) < 0;  // back side: one-sided surfaces
}

RGB GatherKernel::cosineGather(const GatherPoint& p, SampleContext& c, bool minusEmission) const {
  CosineHit h;
  if (!castCosine(p, c.u[0], c.u[1], c, h)) return RGB(0.0);
  const int leaf = locateLeaf(h.prim, h.y);
  const RGB L = minusEmission ? indirectAt(leaf, h.y) : s_.elements()[size_t(leaf)].L;
  return L * kPi;  // pdf cos/pi: the estimate of integral L cos dw is pi L
}

bool GatherKernel::traceCosine(const GatherPoint& p, double u1, double u2, SampleContext& c, GatherPoint& hit) const {
  const auto& el = s_.elements();
  CosineHit h;
  if (!castCosine(p, u1, u2, c, h)) return false;
  const Element& hp = el[h.prim];
  hit.x = h.y - glm::dot(h.y - hp.poly.v[0], hp.normal) * hp.normal;  // onto the plane
  hit.leaf = locateLeaf(h.prim, hit.x);
  hit.n = hp.normal;  // (an element's normal is its patch's)
  return true;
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
