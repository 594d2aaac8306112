#include "Gather.h"
#include "Error.h"
#include "Radiosity.h"
#include "RayScene.h"
#include "Sampling.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <cctype>
#include <numeric>
#include <unordered_map>
#include <glm/vec2.hpp>

namespace rg {

// ---------------------------------------------------------------------------------------------
// Names
// ---------------------------------------------------------------------------------------------
const char* estimatorName(Estimator e) {
  switch (e) {
    case Estimator::Hemisphere: return "hemisphere";
    case Estimator::NextEvent: return "nee";
    case Estimator::FormFactors: return "formfactors";
    case Estimator::LinkImportance: return "links";
    case Estimator::RadiosityFlat: return "flat";
    case Estimator::RadiosityGouraud: return "gouraud";
  }
  return "?";
}
const char* methodName(Method m) { return m == Method::A ? "A" : m == Method::B ? "B" : m == Method::C ? "C" : "D"; }
const char* colourName(ColourMode c) { return c == ColourMode::Sum ? "sum" : "balance"; }

static std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}
Estimator parseEstimator(const std::string& s0) {
  std::string s = lower(s0);
  for (Estimator e : {Estimator::Hemisphere, Estimator::NextEvent, Estimator::FormFactors,
                      Estimator::LinkImportance, Estimator::RadiosityFlat, Estimator::RadiosityGouraud})
    if (s == estimatorName(e)) return e;
  throw Error("unknown estimator '" + s0 + "' (hemisphere, nee, formfactors, links, flat, gouraud)");
}
Method parseMethod(const std::string& s0) {
  std::string s = lower(s0);
  if (s == "a") return Method::A;
  if (s == "b") return Method::B;
  if (s == "c") return Method::C;
  if (s == "d") return Method::D;
  throw Error("unknown method '" + s0 + "' (A, B, C, D)");
}
ColourMode parseColour(const std::string& s0) {
  std::string s = lower(s0);
  if (s == "sum") return ColourMode::Sum;
  if (s == "balance") return ColourMode::Balance;
  throw Error("unknown colour mode '" + s0 + "' (sum, balance)");
}

// ---------------------------------------------------------------------------------------------
// Camera
// ---------------------------------------------------------------------------------------------
PinholeCamera::PinholeCamera(const Camera& c, int w, int h) : width(w), height(h) {
  if (w < 1 || h < 1 || w > 65536 || h > 65536) throw Error("image size must be in 1..65536");
  if (int64_t(w) * h > (int64_t(1) << 27)) throw Error("image larger than 2^27 pixels (3.5 GiB of channels)");
  if (!(c.fovyDeg > 0 && c.fovyDeg < 180)) throw Error("camera field of view must be in (0,180) degrees");
  eye = c.eye;
  Vec3 f = c.target - c.eye;
  if (!(glm::length(f) > 0) || !std::isfinite(glm::length(f))) throw Error("camera target equals its position");
  forward = glm::normalize(f);
  Vec3 r = glm::cross(forward, c.up);
  if (!(glm::length(r) > 1e-12)) throw Error("camera up vector is parallel to the view direction");
  right = glm::normalize(r);
  up = glm::cross(right, forward);
  tanHalf = std::tan(0.5 * c.fovyDeg * M_PI / 180.0);
  aspect = double(w) / double(h);
}

Vec3 PinholeCamera::direction(double px, double py) const {
  double sx = (2.0 * px / width - 1.0) * tanHalf * aspect;
  double sy = (1.0 - 2.0 * py / height) * tanHalf;
  return glm::normalize(forward + sx * right + sy * up);
}

// ---------------------------------------------------------------------------------------------
// Per receiving leaf: the links of the leaf and of its ancestors, with alias tables
// ---------------------------------------------------------------------------------------------
// Packed so that one sample touches one alias cell and one entry: the tables are read at
// random by every gather sample, and the link store and the elements are much larger.
struct Gatherer::Table {
  struct Entry {
    int32_t source;   // source element of the link
    int32_t full;     // the link is proven fully visible
    double pmf[4];    // channel 0..2 and summed-channel probabilities of choosing this entry
  };
  struct Cell {
    double keep;    // Vose: keep this bin with this probability, else take alias
    int32_t alias;
  };
  std::vector<Entry> entries;
  std::vector<Cell> cells[4];  // alias tables: channels 0..2 and 3 = summed channels
  bool empty[4] = {true, true, true, true};
  RGB P;                       // sum_j F_j vis_j L_j^c
  int sample(int c, double u, double& pmf) const {
    const int n = static_cast<int>(entries.size());
    double scaled = u * n;
    int i = std::min(static_cast<int>(scaled), n - 1);
    const Cell& cell = cells[c][i];
    int j = (scaled - i) < cell.keep ? i : cell.alias;
    pmf = entries[j].pmf[c];
    return j;
  }
};

void Gatherer::validate(const GatherOptions& o) {
  if (o.spp < 1 || o.spp > 1 << 20) throw Error("samples per pixel must be in 1..1048576");
  if (o.tile < 1) throw Error("tile size must be >= 1");
  if (o.hitSamples < 1 || o.hitSamples > 1 << 16) throw Error("gather samples per hit must be in 1..65536");
  if (int64_t(o.spp) * o.hitSamples > (int64_t(1) << 24))
    throw Error("samples per pixel times gather samples per hit must be at most 16777216");
  if (o.maxRejection < 1) throw Error("method C needs at least one try");
  if (!(o.occludedWeight >= 0)) throw Error("occluded weight must be >= 0");
  PinholeCamera check(o.camera, o.width, o.height);
  (void)check;
}

Gatherer::Gatherer(const RadiositySolver& s, GatherOptions opt) : s_(s), opt_(std::move(opt)) {
  validate(opt_);
  const auto& el = s_.elements();
  std::vector<double> power;
  for (int p = 0; p < s_.stats().patches; ++p)
    if (!el[p].Le.isBlack()) {
      emitters_.push_back(p);
      power.push_back(el[p].Le.sum() * el[p].area);
    }
  if (int(emitters_.size()) > opt_.neeSumLimit) emitterTable_ = std::make_unique<AliasTable>(power);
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
  if (opt_.estimator == Estimator::RadiosityGouraud) buildGouraud();
}

Gatherer::~Gatherer() = default;

const Gatherer::Table& Gatherer::table(int leaf) const {
  std::call_once(tableOnce_[leaf], [&] {
    auto t = std::make_unique<Table>();
    const auto& el = s_.elements();
    std::vector<double> w[4];
    for (int a = leaf; a >= 0; a = el[a].parent) {
      auto [b, e] = s_.linksOf(a);
      for (const Link* l = b; l != e; ++l) {
        // P_j ~ F_pj * vis_pj * L_j (paper eq. 7, with the link's visibility); links found
        // occluded keep a small defensive weight, so the estimator stays unbiased.
        const double vw = l->vis > 0 ? double(l->vis) : opt_.occludedWeight;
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
    for (int c = 0; c < 4; ++c) t->cells[c].assign(n, Table::Cell{1.0, 0});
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
    tableBytes_.fetch_add(n * (sizeof(Table::Entry) + 4 * sizeof(Table::Cell)), std::memory_order_relaxed);
    tables_[leaf] = std::move(t);
  });
  return *tables_[leaf];
}

// ---------------------------------------------------------------------------------------------
// Geometry helpers
// ---------------------------------------------------------------------------------------------
namespace {
// Distance along the unit direction d from x to the plane of polygon p (normal np); <= 0 if
// the plane is not ahead.
double planeDistance(const Vec3& x, const Vec3& d, const Polygon& p, const Vec3& np) {
  double den = glm::dot(d, np);
  if (!(den < 0)) return 0;
  return glm::dot(p.v[0] - x, np) / den;
}
} // namespace

// Parameters of y in patch p: barycentric (b1, b2) for a triangle, bilinear (u, v) for a
// quad (Newton's method in the patch's plane from its precomputed 2D corners; one step for a
// parallelogram).
struct Gatherer::PatchFrame {
  Vec3 o, t, b;
  glm::dvec2 q1, q2, q3;
  double det = 0;  // triangles and parallelograms: the 2x2 determinant of (q1, q3 or q2)
  bool tri = false, parallelogram = false;
};

void Gatherer::buildPatchFrames() {
  const auto& el = s_.elements();
  frames_.resize(s_.stats().patches);
  for (int p = 0; p < s_.stats().patches; ++p) {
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

// Inverse of the bilinear map (u,v) -> u(1-v) q1 + uv q2 + (1-u)v q3 (q0 at the origin) at X,
// by Newton's method from the centre.
static void inverseBilinear(const glm::dvec2& q1, const glm::dvec2& q2, const glm::dvec2& q3,
                            const glm::dvec2& X, double& u, double& v) {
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

void Gatherer::patchParams(int p, const Vec3& y, double& a, double& b) const {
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
int Gatherer::locateLeaf(int e, const Vec3& y) const {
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

RGB Gatherer::analyticTerm(const Vec3& x, const Vec3& n, int j) const {
  const auto& el = s_.elements();
  if (el[j].isLeaf()) return el[j].L * projectedSolidAngle(x, n, el[j].poly);
  RGB sum(0.0);
  for (int k = 0; k < 4; ++k) sum += analyticTerm(x, n, el[j].firstChild + k);
  return sum;
}

RGB Gatherer::analyticIrradiance(const Vec3& x, int leaf) const {
  const Table& t = table(leaf);
  const Vec3& n = s_.elements()[leaf].normal;
  RGB sum(0.0);
  for (const auto& e : t.entries) sum += analyticTerm(x, n, e.source);
  return sum;
}

// The integrand of I along a direction from x towards source element j (no visibility):
// L~ at the point y where the direction meets j's plane, located among j's leaves; t returns
// the distance to y.
RGB Gatherer::sampleTerm(const Vec3& x, const Vec3& n, int j, const Vec3& dir, double& t) const {
  const Element& e = s_.elements()[j];
  t = planeDistance(x, dir, e.poly, e.normal);
  if (!(t > 0)) return RGB(0.0);
  return s_.elements()[locateLeaf(j, x + t * dir)].L;
}

// One unbiased estimate of the term integral_{A_j} L~ G dA_y for the link's source j.
// Samplers for the links of one hit point x, kept while x stays the same: with several gather
// samples per hit the dominant links are drawn again and again, and building a spherical
// polygon or (theta,phi)-box sampler costs more than sampling it.
struct Gatherer::HitCache {
  static constexpr int kSlots = 16;
  int saKey[kSlots], cbKey[kSlots];
  SolidAngleSampler sa[kSlots];
  CosineBoxSampler cb[kSlots];
  double cbPsa[kSlots];
};
std::unique_ptr<Gatherer::HitCache, void (*)(Gatherer::HitCache*)> Gatherer::makeHitCache() {
  auto* c = new HitCache;
  resetHitCache(*c);
  return {c, [](HitCache* p) { delete p; }};
}
void Gatherer::resetHitCache(HitCache& c) {
  for (int i = 0; i < HitCache::kSlots; ++i) c.saKey[i] = c.cbKey[i] = -1;
}

struct Gatherer::ShadowBatch {
  int n = 0;
  Vec3 o[16], d[16];
  double tmax[16];
  RGB value[16];
  RGB accum{0.0};
};

void Gatherer::flushShadows(ShadowBatch& b) const {
  if (b.n == 0) return;
  bool blocked[16];
  s_.rayScene().occluded16(b.o, b.d, b.tmax, b.n, blocked);
  for (int k = 0; k < b.n; ++k)
    if (!blocked[k]) b.accum += b.value[k];
  b.n = 0;
}

// `value` if y (normal ny) is visible from x (normal nx): tested now, or deferred to the batch.
RGB Gatherer::shadowed(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, const RGB& value,
                       uint64_t rays[3], ShadowBatch* batch) const {
  const RayScene& rs = s_.rayScene();
  Vec3 o, d;
  double tmax;
  if (!rs.shadowSegment(x, nx, y, ny, o, d, tmax)) return value;
  ++rays[1];
  if (!batch) return rs.occluded(o, d, tmax) ? RGB(0.0) : value;
  batch->o[batch->n] = o;
  batch->d[batch->n] = d;
  batch->tmax[batch->n] = tmax;
  batch->value[batch->n] = value;
  if (++batch->n == 16) flushShadows(*batch);
  return RGB(0.0);
}

RGB Gatherer::estimateLink(const Vec3& x, const Vec3& n, int source, bool full, Method m, Rng& rng,
                           const double* u, uint64_t rays[3], HitCache* cache, double weight,
                           ShadowBatch* batch) const {
  const auto& el = s_.elements();
  const Element& j = el[source];
  if (m == Method::D) {
    if (full) return analyticTerm(x, n, source) * weight;
    m = Method::B;  // D needs a fully visible link; otherwise sample it
  }
  if (m == Method::A) {
    // A point uniform in j's area: descend to a leaf choosing children by area (one uniform,
    // remapped at each level), then uniform in the leaf. No point location is needed.
    double u0 = rng.uniform();
    int leaf = source;
    while (!el[leaf].isLeaf()) {
      const auto& cdf = sampling_[leaf].childCdf;  // one cache line instead of four elements
      int k = 0;
      while (k < 3 && u0 >= cdf[k]) ++k;
      const double lo = k ? cdf[k - 1] : 0.0, hi = k < 3 ? cdf[k] : 1.0;
      u0 = std::min((u0 - lo) / (hi - lo), 0x1.fffffffffffffp-1);
      leaf = el[leaf].firstChild + k;
    }
    double u1, u2;
    if (u) { u1 = u[0]; u2 = u[1]; }  // the pixel's stratified pair
    else { u1 = rng.uniform(); u2 = rng.uniform(); }  // fixed order: argument order is unspecified
    Vec3 y = el[leaf].poly.sampleUniform(u1, u2, sampling_[leaf].firstTriangle);
    Vec3 d = y - x;
    double r2 = glm::dot(d, d);
    if (!(r2 > 0)) return RGB(0.0);
    double r = std::sqrt(r2);
    double cx = glm::dot(d, n) / r, cy = -glm::dot(d, j.normal) / r;
    if (cx <= 0 || cy <= 0) return RGB(0.0);
    return shadowed(x, n, y, j.normal, el[leaf].L * (weight * j.area * cx * cy / r2), rays, batch);
  }
  if (m == Method::C) {
    CosineBoxSampler local;
    const CosineBoxSampler* cbp = &local;
    double psa = -1;
    if (cache) {
      const int slot = source % HitCache::kSlots;
      if (cache->cbKey[slot] != source) {
        cache->cb[slot] = CosineBoxSampler(x, n, j.poly);
        cache->cbPsa[slot] = cache->cb[slot].valid() ? cache->cb[slot].polygonProjectedSolidAngle() : 0.0;
        cache->cbKey[slot] = source;
      }
      cbp = &cache->cb[slot];
      psa = cache->cbPsa[slot];
    } else {
      local = CosineBoxSampler(x, n, j.poly);
    }
    const CosineBoxSampler& cb = *cbp;
    if (!cb.valid()) return RGB(0.0);  // j is behind x or below its horizon: the term is 0
    bool accepted = false;
    Vec3 d = cb.sampleRejection(rng, opt_.maxRejection, &accepted);
    if (accepted) {
      double t;
      RGB L = sampleTerm(x, n, source, d, t);
      if (!(t > 0)) return RGB(0.0);
      return shadowed(x, n, x + t * d, j.normal, L * (weight * (psa >= 0 ? psa : cb.polygonProjectedSolidAngle())),
                      rays, batch);
    }
    // No acceptance within maxRejection tries: an independent method-B estimate of the same
    // term keeps the estimator unbiased.
  }
  SolidAngleSampler local;
  const SolidAngleSampler* sap = &local;
  if (cache) {
    const int slot = source % HitCache::kSlots;
    if (cache->saKey[slot] != source) {
      cache->sa[slot] = SolidAngleSampler(x, j.poly);
      cache->saKey[slot] = source;
    }
    sap = &cache->sa[slot];
  } else {
    local = SolidAngleSampler(x, j.poly);
  }
  const SolidAngleSampler& sa = *sap;
  if (!sa.valid()) return RGB(0.0);
  double u1, u2;
  if (u && m == Method::B) { u1 = u[0]; u2 = u[1]; }  // the pixel's stratified pair
  else { u1 = rng.uniform(); u2 = rng.uniform(); }
  Vec3 d = sa.sample(u1, u2);
  double c = glm::dot(d, n);
  if (c <= 0) return RGB(0.0);
  double t;
  RGB L = sampleTerm(x, n, source, d, t);
  if (!(t > 0)) return RGB(0.0);
  return shadowed(x, n, x + t * d, j.normal, L * (weight * sa.solidAngle() * c), rays, batch);
}

RGB Gatherer::sampleIrradiance(const Vec3& x, int leaf, Rng& rng, int stratum, int strata,
                               const double u[2], uint64_t rays[3], HitCache* cache,
                               ShadowBatch* batch) const {
  const auto& el = s_.elements();
  const Element& p = el[leaf];
  const Vec3& n = p.normal;
  const RayScene& rs = s_.rayScene();
  auto hemisphere = [&](bool minusEmission) {
    Vec3 t, b;
    makeFrame(n, t, b);
    Vec3 l = sampleCosineHemisphere(u[0], u[1]);
    Vec3 d = glm::normalize(l.x * t + l.y * b + l.z * n);
    ++rays[2];
    auto h = rs.intersect(rs.spawn(x, n, d), d);
    if (h.prim < 0) return RGB(0.0);
    const Element& hp = el[h.prim];
    if (glm::dot(d, hp.normal) >= 0) return RGB(0.0);  // back side: one-sided surfaces
    const Element& q = el[locateLeaf(h.prim, h.p)];
    RGB L = minusEmission ? q.L - q.Le : q.L;
    return L * M_PI;  // pdf cos/pi: the estimate of integral L cos dw is pi L
  };
  switch (opt_.estimator) {
    case Estimator::Hemisphere: return hemisphere(false);
    case Estimator::NextEvent: {
      // Direct light from L~e: one solid-angle sample per emitter patch (or, with many
      // emitters, of one emitter chosen by power), visibility by a shadow ray.
      auto light = [&](int e, double w) {
        SolidAngleSampler sa(x, el[e].poly);
        if (!sa.valid()) return RGB(0.0);
        const double u1 = rng.uniform(), u2 = rng.uniform();
  Vec3 d = sa.sample(u1, u2);
        double c = glm::dot(d, n);
        if (c <= 0) return RGB(0.0);
        double t = planeDistance(x, d, el[e].poly, el[e].normal);
        if (!(t > 0)) return RGB(0.0);
        return shadowed(x, n, x + t * d, el[e].normal, el[e].Le * (w * sa.solidAngle() * c), rays, batch);
      };
      RGB direct(0.0);
      if (emitterTable_) {
        double p = 0;
        int k = emitterTable_->sample(rng.uniform(), &p);
        if (k >= 0 && p > 0) direct = light(emitters_[k], 1.0 / p);
      } else {
        for (int e : emitters_) direct += light(e, 1.0);
      }
      return direct + hemisphere(true);
    }
    case Estimator::FormFactors: {
      const Table& tb = table(leaf);
      RGB sum(0.0);
      for (const auto& e : tb.entries) {
        if (el[e.source].L.isBlack()) continue;
        sum += estimateLink(x, n, e.source, e.full, Method::D, rng, nullptr, rays, cache, 1.0, batch);  // D if full, else B
      }
      return sum;
    }
    case Estimator::LinkImportance: {
      const Table& tb = table(leaf);
      if (tb.empty[3]) return RGB(0.0);
      int j = -1;
      double pj = 0;
      const double uc = strata > 1 ? (stratum + rng.uniform()) / strata : rng.uniform();
      if (opt_.colour == ColourMode::Sum) {
        j = tb.sample(3, uc, pj);
      } else {
        // Balance heuristic (Veach & Guibas 1995) over the three channel pdfs, with the
        // pixel's samples allotted to the channels in proportion to P^c (stratified over the
        // pixel): weight 1 / sum_c (n_c/N) P^c_j.
        const double tot = tb.P.sum();
        double acc = 0;
        int ch = 2;
        for (int c = 0; c < 3; ++c) {
          acc += tb.P[c] / tot;
          if (uc < acc) { ch = c; break; }
        }
        while (tb.empty[ch]) ch = (ch + 1) % 3;
        double unused;
        j = tb.sample(ch, rng.uniform(), unused);
        const auto& pm = tb.entries[j].pmf;
        pj = (tb.P[0] * pm[0] + tb.P[1] * pm[1] + tb.P[2] * pm[2]) / tot;
      }
      if (j < 0 || !(pj > 0)) return RGB(0.0);
      const auto& e = tb.entries[j];
      return estimateLink(x, n, e.source, e.full, opt_.method, rng, u, rays, cache, 1.0 / pj, batch);
    }
    default: return RGB(0.0);
  }
}

RGB Gatherer::sampleRadiance(const Vec3& x, int leaf, Rng& rng, int stratum, int strata,
                             const double u[2], uint64_t rays[3]) const {
  const Element& p = s_.elements()[leaf];
  if (opt_.estimator == Estimator::RadiosityFlat) return p.L;
  if (opt_.estimator == Estimator::RadiosityGouraud) return gouraud(x, leaf);
  RGB I = sampleIrradiance(x, leaf, rng, stratum, strata, u, rays);
  return p.Le + p.rho * I * (1.0 / M_PI);
}

// ---------------------------------------------------------------------------------------------
// Gouraud display: radiance averaged (area-weighted) at the vertices shared by the leaves of
// one input face, interpolated inside each leaf.
// ---------------------------------------------------------------------------------------------
void Gatherer::buildGouraud() {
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
  std::unordered_map<Key, std::pair<RGB, double>, Hash> acc;
  // Patches of one input face share vertices; the mesh tells which face a patch came from.
  std::vector<int> srcFace(el.size());
  for (size_t i = 0; i < el.size(); ++i) srcFace[i] = s_.patchSourceFace(el[i].patch);
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    for (int k = 0; k < el[i].poly.n; ++k) {
      auto& a = acc[key(el[i].poly.v[k], srcFace[i])];
      a.first += el[i].L * el[i].area;
      a.second += el[i].area;
    }
  }
  cornerL_.assign(el.size(), {});
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    for (int k = 0; k < el[i].poly.n; ++k) {
      const auto& a = acc[key(el[i].poly.v[k], srcFace[i])];
      cornerL_[i][k] = a.second > 0 ? a.first / a.second : el[i].L;
    }
  }
}

RGB Gatherer::gouraud(const Vec3& x, int leaf) const {
  const Element& e = s_.elements()[leaf];
  const Polygon& p = e.poly;
  const auto& c = cornerL_[leaf];
  if (p.n == 3) {
    double a = p.area();
    if (!(a > 0)) return e.L;
    double w0 = glm::dot(glm::cross(p.v[1] - x, p.v[2] - x), e.normal) * 0.5 / a;
    double w1 = glm::dot(glm::cross(p.v[2] - x, p.v[0] - x), e.normal) * 0.5 / a;
    double w2 = 1 - w0 - w1;
    return c[0] * w0 + c[1] * w1 + c[2] * w2;
  }
  // Inverse bilinear map by Newton's method in the element's plane.
  Vec3 t, b;
  makeFrame(e.normal, t, b);
  auto P2 = [&](const Vec3& v) { return glm::dvec2(glm::dot(v - p.v[0], t), glm::dot(v - p.v[0], b)); };
  double u, v;
  inverseBilinear(P2(p.v[1]), P2(p.v[2]), P2(p.v[3]), P2(x), u, v);
  u = std::clamp(u, 0.0, 1.0);
  v = std::clamp(v, 0.0, 1.0);
  return c[0] * ((1 - u) * (1 - v)) + c[1] * (u * (1 - v)) + c[2] * (u * v) + c[3] * ((1 - u) * v);
}

// ---------------------------------------------------------------------------------------------
// Rendering
// ---------------------------------------------------------------------------------------------
namespace {
// n stratified 2D points in [0,1)^2: a jittered k x k grid when n = k^2, else Latin hypercube.
void stratified2D(int n, Rng& rng, std::vector<double>& out) {
  out.resize(2 * size_t(n));
  int k = static_cast<int>(std::lround(std::sqrt(double(n))));
  if (k * k == n) {
    for (int i = 0; i < n; ++i) {
      out[2 * i] = (i % k + rng.uniform()) / k;
      out[2 * i + 1] = (i / k + rng.uniform()) / k;
    }
    return;
  }
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.next() % uint32_t(i + 1)]);
  for (int i = 0; i < n; ++i) {
    out[2 * i] = (i + rng.uniform()) / n;
    out[2 * i + 1] = (perm[i] + rng.uniform()) / n;
  }
}
void shuffle(std::vector<int>& v, Rng& rng) {
  for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) std::swap(v[i], v[rng.next() % uint32_t(i + 1)]);
}
} // namespace

Image Gatherer::render() {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  PinholeCamera cam(opt_.camera, opt_.width, opt_.height);
  Image img(opt_.width, opt_.height);
  const int W = opt_.width, H = opt_.height, T = opt_.tile, N = opt_.spp, K = opt_.hitSamples;
  const int tilesX = (W + T - 1) / T, tilesY = (H + T - 1) / T;
  std::atomic<uint64_t> nCam{0}, nShadow{0}, nHemi{0};
  const RayScene& rs = s_.rayScene();
  const auto& el = s_.elements();

  auto renderTile = [&](int tile) {
    const int tx = tile % tilesX, ty = tile / tilesX;
    uint64_t rays[3] = {0, 0, 0};
    auto cache = makeHitCache();
    std::vector<double> pix, dirs;
    std::vector<int> order(N);
    for (int py = ty * T; py < std::min(H, (ty + 1) * T); ++py)
      for (int px = tx * T; px < std::min(W, (tx + 1) * T); ++px) {
        const uint64_t pixel = uint64_t(py) * uint64_t(W) + uint64_t(px);
        Rng rng(hashCombine(opt_.seed, pixel), 0x5bd1e995u);
        stratified2D(N, rng, pix);
        stratified2D(N * K, rng, dirs);
        std::iota(order.begin(), order.end(), 0);
        shuffle(order, rng);  // decorrelate the pixel strata from the direction strata
        RGB mean(0.0), m2(0.0);
        for (int i = 0; i < N; ++i) {
          Vec3 d = cam.direction(px + pix[2 * i], py + pix[2 * i + 1]);
          ++rays[0];
          auto h = rs.intersect(cam.eye, d);
          RGB v(0.0);
          if (h.prim >= 0 && glm::dot(d, el[h.prim].normal) < 0) {
            const Element& pe = el[h.prim];
            Vec3 x = h.p - glm::dot(h.p - pe.poly.v[0], pe.normal) * pe.normal;  // onto the plane
            int leaf = locateLeaf(h.prim, x);
            if (K == 1) {
              const int s = order[i];
              const double u[2] = {dirs[2 * s], dirs[2 * s + 1]};
              v = sampleRadiance(x, leaf, rng, s, N, u, rays);
            } else if (opt_.estimator == Estimator::RadiosityFlat || opt_.estimator == Estimator::RadiosityGouraud) {
              v = sampleRadiance(x, leaf, rng, 0, 1, nullptr, rays);
            } else {
              // K gather samples at this hit, on strata order[i]*K .. order[i]*K+K-1, sharing
              // the samplers built for x's links.
              // Their shadow rays go to Embree 16 at a time, as packets from x.
              resetHitCache(*cache);
              ShadowBatch batch;
              RGB I(0.0);
              for (int k = 0; k < K; ++k) {
                const int s = order[i] * K + k;
                const double u[2] = {dirs[2 * s], dirs[2 * s + 1]};
                I += sampleIrradiance(x, leaf, rng, s, N * K, u, rays, cache.get(), &batch);
              }
              flushShadows(batch);
              I += batch.accum;
              v = el[leaf].Le + el[leaf].rho * I * (1.0 / (M_PI * K));
            }
          }
          // Welford's running mean and variance, per channel.
          RGB delta = v - mean;
          mean += delta * (1.0 / (i + 1));
          m2 += delta * (v - mean);
        }
        const size_t o = size_t(pixel);
        for (int c = 0; c < 3; ++c) {
          img.rgb[3 * o + c] = static_cast<float>(mean[c]);
          img.stdErr[3 * o + c] = N > 1 ? static_cast<float>(std::sqrt(std::max(0.0, m2[c]) / (N - 1) / N)) : 0.f;
        }
        img.samples[o] = static_cast<float>(N * K);
      }
    nCam += rays[0];
    nShadow += rays[1];
    nHemi += rays[2];
  };

  tbb::task_arena arena(opt_.threads > 0 ? opt_.threads : tbb::task_arena::automatic);
  const int total = tilesX * tilesY;
  // Rows of tiles in parallel; progress is reported between rows from the calling thread.
  for (int row = 0; row < tilesY; ++row) {
    arena.execute([&] {
      tbb::parallel_for(row * tilesX, (row + 1) * tilesX, [&](int t) { renderTile(t); });
    });
    if (opt_.progress && !opt_.progress(double((row + 1) * tilesX) / total)) throw Error("gather: aborted");
  }

  stats_.timeRender = std::chrono::duration<double>(Clock::now() - t0).count();
  stats_.cameraRays = nCam;
  stats_.shadowRays = nShadow;
  stats_.hemisphereRays = nHemi;
  stats_.samples = uint64_t(W) * uint64_t(H) * uint64_t(N) * uint64_t(K);
  stats_.tablesBuilt = tablesBuilt_;
  stats_.tableBytes = double(tableBytes_);
  const double allRays = double(stats_.cameraRays + stats_.shadowRays + stats_.hemisphereRays);
  stats_.mraysPerSec = stats_.timeRender > 0 ? allRays / stats_.timeRender * 1e-6 : 0;
  RGB m(0.0);
  double se = 0;
  for (size_t i = 0; i < size_t(W) * H; ++i)
    for (int c = 0; c < 3; ++c) {
      m[c] += img.rgb[3 * i + c];
      se += img.stdErr[3 * i + c];
    }
  stats_.mean = m * (1.0 / (double(W) * H));
  stats_.meanStdErr = se / (3.0 * W * H);
  return img;
}

} // namespace rg
