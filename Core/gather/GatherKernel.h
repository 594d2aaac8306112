#pragma once
// The services every final-gather estimator draws on, over one radiosity solution:
// - the per-receiver link tables: the links of a leaf and of its ancestors, with alias tables of
//   P_j ~ F_pj vis_pj L_j per channel and for the summed channels (paper eq. 7);
// - point location in the element hierarchy (O(1) per level, from the patch's parameters);
// - the one shadow-ray path of every estimator, immediate or batched into Embree packets;
// - the exact terms of fully visible links (Lambert's formula);
// - the per-hit cache of samplers and the cosine hemisphere gather shared by 2.1 and 2.2.
// The sample's state travels in small named structs: GatherPoint, SampleContext, RayCounts.
#include "geometry/Geometry.h"
#include "radiosity/Solution.h"
#include "sampling/Sampling.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>
#include <glm/vec2.hpp>

namespace rg {

class RadiositySolution;
class RayScene;
struct Element;

/// Rays cast, by kind.
struct RayCounts {
  uint64_t camera = 0, shadow = 0, hemisphere = 0;
  /// Rays that measure the guided hemisphere's grids (HemisphereGuide), and the pre-pass's that
  /// counts the samples per leaf: none of the image's samples.
  uint64_t guide = 0;
  RayCounts& operator+=(const RayCounts& o) {
    camera += o.camera;
    shadow += o.shadow;
    hemisphere += o.hemisphere;
    guide += o.guide;
    return *this;
  }
};

/// The point gathered at: x on the plane of leaf element `leaf`, n that element's normal.
struct GatherPoint {
  Vec3 x;
  Vec3 n;
  int leaf = -1;
};

/// Samplers built for the links of one hit point x, kept while x stays the same: with several
/// gather samples per hit the dominant links are drawn again and again, and building a
/// spherical polygon or (theta,phi)-box sampler costs more than sampling it. Reset when x changes.
struct HitCache {
  static constexpr int kSlots = 16;
  int saKey[kSlots], cbKey[kSlots];
  SolidAngleSampler sa[kSlots];
  CosineBoxSampler cb[kSlots];
  double cbPsa[kSlots];
  bool controlDone = false;  ///< nee's control-variate integral at x (GatherOptions::controlTerms)
  RGB control{0.0};
  HitCache() { reset(); }
  void reset() {
    for (int i = 0; i < kSlots; ++i) saKey[i] = cbKey[i] = -1;
    controlDone = false;
  }
};

/// Shadow rays deferred by the samples of one hit: their values are added to accum when the
/// batch is flushed (16 at a time, as one Embree packet).
struct ShadowBatch {
  int n = 0;
  Vec3 o[16], d[16];
  double tmax[16];
  RGB value[16];
  RGB accum{0.0};
};

/// Everything one gather sample draws on besides the point.
struct SampleContext {
  SampleContext(Rng& r, RayCounts& c) : rng(r), rays(c) {}
  Rng& rng;
  RayCounts& rays;
  double u[2] = {0.5, 0.5};        ///< the sample's pair from the pixel's stratified set
  /// All of the sample's direction pairs (IrradianceEstimator::directionPairs(), u the first):
  /// uh[2m], uh[2m + 1] for m < pairs. Null for one pair (then u is it).
  const double* uh = nullptr;
  int pairs = 1;
  /// A second stratified pair, for the first point's emitter samples (DirectLight), with its
  /// own permutation: used once, by the first DirectLight::estimate of the sample (which
  /// clears `light`); later bounces and contexts without it draw from rng.
  double ul[2] = {0.5, 0.5};
  bool light = false;
  int stratum = 0, strata = 1;     ///< stratifies the discrete choices over a pixel's samples
  HitCache* cache = nullptr;       ///< optional: samplers kept across samples at the same x
  ShadowBatch* batch = nullptr;    ///< optional: defer the shadow rays into packets
};

/// A receiving leaf's links (its own and its ancestors'), packed so that one sample touches one
/// alias cell and one entry: the tables are read at random by every gather sample, and the link
/// store and the elements are much larger.
struct LinkTable {
  struct Entry {
    int32_t source;   // source element of the link
    int32_t full;     // the link is proven fully visible
    double pmf[4];    // channel 0..2 and summed-channel probabilities of choosing this entry
    float vis;        // the visibility weight of the choice (the defensive one if found occluded)
    uint8_t control = 0;  // one of the control-variate links (GatherKernel's controlTerms)
  };
  struct Cell {
    double keep;    // Vose: keep this bin with this probability, else take alias
    int32_t alias;
  };
  std::vector<Entry> entries;
  std::vector<std::pair<int32_t, int32_t>> bySource;  // (source, entry), sorted: findSource
  std::vector<Cell> cells[4];  // alias tables: channels 0..2 and 3 = summed channels
  bool empty[4] = {true, true, true, true};
  RGB P;                       // sum_j F_j vis_j L_j^c
  /// The control-variate links (entries, at most GatherKernel's controlTerms): fully visible
  /// element sources, those carrying the most indirect light F_pj (L_j - Le_j) first.
  std::vector<int32_t> control;
  /// The control's constant over the rest of the hemisphere (every direction whose link is not
  /// a control link, misses included): the table's estimate of the rest's average L - Le.
  RGB controlRest{0.0};
  /// The entry whose source is element s, or -1.
  int findSource(int s) const {
    auto it = std::lower_bound(bySource.begin(), bySource.end(), std::make_pair(int32_t(s), int32_t(-1)));
    return it != bySource.end() && it->first == s ? it->second : -1;
  }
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


/// Distance along the unit direction d from x to the plane of polygon p (normal np); <= 0 if
/// the plane is not ahead.
double planeDistance(const Vec3& x, const Vec3& d, const Polygon& p, const Vec3& np);

class GatherKernel {
public:
  /// occludedWeight: the defensive choice weight of links the solver found occluded, relative
  /// to F*L (keeps link importance sampling unbiased if the solver's rays missed a gap).
  /// indirect: the tables weigh links by L_j - Le_j instead of L_j (for estimators that sample
  /// the emitters apart).
  /// controlTerms: the number of control-variate links each table marks (LinkTable::control).
  GatherKernel(const RadiositySolution& s, double occludedWeight, bool indirect = false, int controlTerms = 0);
  ~GatherKernel();

  const RadiositySolution& solution() const { return s_; }
  const std::vector<Element>& elements() const;
  const RayScene& rayScene() const;
  int patches() const;

  /// The leaf's link table: built once, lazily, shared by all threads.
  const LinkTable& table(int leaf) const;
  uint64_t tablesBuilt() const { return tablesBuilt_; }
  double tableBytes() const { return double(tableBytes_); }

  /// Leaf element under element e that contains point y (y in e's plane): the solution's.
  int locateLeaf(int e, const Vec3& y) const;
  /// Method A's descent: a leaf under `source` chosen by area with the uniform u0, which is
  /// remapped to a fresh uniform on the way.
  int areaLeaf(int source, double& u0) const;
  /// Area of triangle (v0 v1 v2) over the element's area (quads), for uniform area sampling.
  double firstTriangle(int e) const { return sampling_[e].firstTriangle; }
  /// L - Le of element e, from a compact copy (24 bytes an element, not an Element's 248: a
  /// hemisphere sample reads it at a random leaf).
  const RGB& indirectRadiance(int e) const { return indirectL_[size_t(e)]; }
  /// L~ - L~e read at the point y of leaf `leaf` (on its plane): the leaf's average, plus, once
  /// enableLinearRead() has run, a linear term that integrates to 0 over the leaf
  /// (GatherOptions::read).
  RGB indirectAt(int leaf, const Vec3& y) const {
    const RGB& a = indirectL_[size_t(leaf)];
    if (linear_.empty()) return a;
    const LinearRead& l = linear_[size_t(leaf)];
    const Vec3 d = y - l.centre;
    return RGB(a.r + glm::dot(l.grad[0], d), a.g + glm::dot(l.grad[1], d), a.b + glm::dot(l.grad[2], d));
  }
  /// Builds the linear terms of indirectAt: per leaf and channel, the gradient of the plane
  /// fitted (least squares) through its corner values (cornerRadiance), about its area centroid,
  /// limited so that the value at every corner stays between the least and the greatest of the
  /// leaf's average and its corner values (a Barth-Jespersen limiter): never negative, and the
  /// leaf's integral is still its average's.
  /// gatheredCorners: the corner values by a point gather (cornerRadianceByPointGather, seeded
  /// by seed) instead of the neighbours' averages (cornerRadiance; GatherOptions::Read).
  void enableLinearRead(bool gatheredCorners = false, uint64_t seed = 0);
  /// Irradiance / pi at the m points x (on leaf's plane) from the links of the leaf and its
  /// ancestors, into out: sum over links of vis * L_source * projectedSolidAngle(x -> source)
  /// (A cos cos / r^2 from beyond 8 source radii; a cluster source: vis * pi F * its radiance
  /// seen from x). A partly visible emitter's vis is measured at each point by about `rays`
  /// shadow rays (a jittered grid on it, kernel-weighted, from the stream), where its light
  /// varies most; with rays = 0, and for every other link, vis is the solver's.
  void pointIrradiance(int leaf, const Vec3* x, int m, int rays, uint64_t stream, RGB* out) const;
  /// Rays per partly visible emitter link at each point of cornerRadianceByPointGather.
  static constexpr int kCornerRays = 16;
  /// Per leaf, L - Le at each corner: the leaf's average times the point gather's ratio there to
  /// its mean over the corners (pointIrradiance, each channel, kCornerRays), so that the gather
  /// gives the variation's shape and the solution its level; cornerRadiance where either is 0.
  std::vector<std::array<RGB, 4>> cornerRadianceByPointGather(uint64_t seed) const;
  /// Per leaf (other elements: zeros), L at each corner (minus Le with `indirect`): the
  /// area-weighted average over the leaves of the same input face that share that vertex.
  std::vector<std::array<RGB, 4>> cornerRadiance(bool indirect) const;

  /// Sum over source's leaf descendants k of L_k * projectedSolidAngle(x -> k): the exact value
  /// of integral_{A_source} L~ G dA_y / 1 when the source is fully visible from x.
  RGB analyticTerm(const Vec3& x, const Vec3& n, int source) const;
  /// The control variate of a cosine-hemisphere sample of L~ - L~e at p: g = L_j - Le_j
  /// (the source element's average) over the solid angle Omega_j of each control link j of p's
  /// table, and the constant LinkTable::controlRest over the rest of the hemisphere. The Omega_j
  /// are disjoint (the sources are fully visible), so controlIntegral, the integral of g cos dw,
  /// is exact: sum_j g_j psa_j + rest (pi - sum_j psa_j), by Lambert's formula with no ray.
  /// controlValue is g at a hit on leaf `leaf` (the one link that carries it decides; leaf -1:
  /// a miss or a back face, where g is the rest's constant).
  RGB controlIntegral(const GatherPoint& p, const LinkTable& tb) const;
  RGB controlValue(const LinkTable& tb, int leaf) const;
  /// The entry of tb whose element source holds leaf `leaf` (the one link of the table that
  /// carries a point on it: hierarchical radiosity links every pair once), or -1 when none does
  /// (a cluster link carries it, or none).
  int elementCarrier(const LinkTable& tb, int leaf) const;
  /// The exact I(x) when every link of the leaf (and its ancestors) is fully visible.
  RGB analyticIrradiance(const Vec3& x, int leaf) const;
  /// L~ where the direction dir from x meets source's plane, located among its leaves; t
  /// returns the distance (<= 0: the plane is not ahead, and the value is 0). No visibility.
  RGB sampleTerm(const Vec3& x, int source, const Vec3& dir, double& t, bool minusEmission = false) const;

  /// The one shadow-ray path: `value` if y (normal ny) is visible from x (normal nx), counted
  /// in c.rays; with c.batch the ray is deferred (0 is returned, the value lands in the batch).
  RGB shadowed(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, const RGB& value,
               SampleContext& c) const;
  void flushShadows(ShadowBatch& b) const;

  /// One cosine-weighted hemisphere sample at p from c.u: pi * L~ at the hit (minus its
  /// emission when minusEmission), 0 on a miss or a back face.
  RGB cosineGather(const GatherPoint& p, SampleContext& c, bool minusEmission) const;
  /// The point seen from p in the cosine-distributed direction made from (u1, u2): false if the
  /// ray leaves the scene or meets a back side. hit.x lies on the hit leaf's plane.
  bool traceCosine(const GatherPoint& p, double u1, double u2, SampleContext& c, GatherPoint& hit) const;
  /// The ray of cosineGather and traceCosine: the cosine-distributed direction d made from
  /// (u1, u2), and the front side it meets (prim, at point y as Embree returns it). False if the
  /// ray leaves the scene or meets a back side.
  struct CosineHit {
    Vec3 d, y;
    int prim = -1;
  };
  bool castCosine(const GatherPoint& p, double u1, double u2, SampleContext& c, CosineHit& h) const;

  /// Cluster sources (Link::source a clusterRef): a patch of cluster c chosen in proportion to
  /// A_j w_j, w_j its radiance summed over channels (minus its emission with `indirect`), from
  /// the uniform u, which is remapped to a fresh uniform; pdf returns A_j w_j / P_c. -1 if the
  /// cluster is black (P_c = 0: its term is 0).
  int clusterPatch(int c, double& u, double& pdf) const;
  /// A_j w_j of patch j (0 without a cluster tree).
  double clusterPatchWeight(int j) const {
    if (clusterCum_.empty()) return 0;
    const size_t i = size_t(s_.clusters().positionOf(j));
    return clusterCum_[i + 1] - clusterCum_[i];
  }
  /// P_c = sum over the cluster's patches of A_j w_j.
  double clusterPower(int c) const;
  /// The radiance the link tables weigh a cluster source with, seen from x (normal n): the
  /// solution's clusterRadianceSeen plus 1/20 of the cluster's brightest patch, so that a
  /// cluster with any light keeps a positive choice weight (and the estimator stays unbiased).
  RGB clusterChoiceRadiance(int c, const Vec3& x, const Vec3& n) const;

  /// The solid-angle / cosine-box samplers of `source` as seen from x, from c.cache if any.
  const SolidAngleSampler& solidAngleSampler(const Vec3& x, int source, SampleContext& c,
                                             SolidAngleSampler& local) const;
  const CosineBoxSampler& cosineBoxSampler(const Vec3& x, const Vec3& n, int source, SampleContext& c,
                                           CosineBoxSampler& local, double& psa) const;

private:

  const RadiositySolution& s_;
  double occludedWeight_;
  bool indirect_;
  int controlTerms_;
  mutable std::vector<std::unique_ptr<LinkTable>> tables_;
  mutable std::unique_ptr<std::once_flag[]> tableOnce_;
  mutable std::atomic<uint64_t> tablesBuilt_{0};
  mutable std::atomic<uint64_t> tableBytes_{0};
  struct ElementSampling {
    double childCdf[3] = {0.25, 0.5, 0.75};  ///< cumulative area fractions of children 0..2
    double firstTriangle = 0.5;              ///< quads: area(v0 v1 v2) / area
  };
  std::vector<ElementSampling> sampling_;
  std::vector<RGB> indirectL_;  ///< per element, L - Le
  struct LinearRead {
    Vec3 centre{0.0};
    Vec3 grad[3] = {Vec3(0.0), Vec3(0.0), Vec3(0.0)};
  };
  std::vector<LinearRead> linear_;  ///< per element, empty unless enableLinearRead()
  std::vector<double> clusterCum_;  ///< prefix sums of A_j w_j over the cluster tree's patch order
  std::vector<double> clusterCumAll_;  ///< the same of A_j L_j (emission included)
};

} // namespace rg
