// "mis": the emitters apart, as next-event estimation does (DirectLight: every emitter patch,
// one solid-angle sample each), and the rest, L~ - L~e, by link importance sampling (method B,
// links chosen by F_pj vis_pj (L_j - Le_j)) and cosine-hemisphere sampling, combined by
// one-sample multiple importance sampling with the balance heuristic (Veach & Guibas 1995).
//
// For the rest, each sample picks the hemisphere strategy with probability a (GatherOptions::misHemisphere),
// else the link strategy (a link j with P_j ~ F_pj vis_pj L_j, then a direction uniform in j's
// solid angle Omega_j, or, farther than lightAreaBeyond of j's radii, a point uniform in its area:
// direction density p_j = 1/Omega_j or r^2 / (A_j cos_y)). Either way the estimate of
// I = integral L~ cos dw is
//     f(w) / (a cos/pi + (1-a) P_j p_j(w)),   f = (L~ - L~e)(y) cos(theta_x),
// where j is the link whose source holds the point y seen in direction w. In hierarchical
// radiosity every pair (x, y) is carried by exactly one link of x's leaf or its ancestors, so j
// is found by walking up from y's leaf (LinkTable::findSource); a point that no link carries has
// P_j = 0 and only the hemisphere strategy sees it.
//
// Why: the link estimator's weight Omega_j/P_j is unbounded where the point form factor F(x->j)
// is far above the receiver's average F_pj (near creases and shared edges), and where a link the
// solver found occluded is visible from x (weight 1/occludedWeight). Here every weight is at
// most pi L~/(a cos) * cos = pi L~ / a: the heavy tails are cut at the cost of a fraction a of
// samples that ignore the links' knowledge.
#include "gather/DirectLight.h"
#include "gather/Estimator.h"
#include "gather/Gather.h"
#include "gather/LinkMethods.h"
#include "radiosity/Radiosity.h"

namespace rg {
namespace {
class LinkMis final : public IrradianceEstimator {
public:
  LinkMis(const GatherKernel& k, const GatherOptions& o)
      : k_(k), direct_(k, o.neeSumLimit, o.lightAreaBeyond), colour_(o.colour), a_(o.misHemisphere),
        far2_(o.lightAreaBeyond * o.lightAreaBeyond) {}

  RGB irradiance(const GatherPoint& p, SampleContext& c) const override {
    const RGB direct = direct_.estimate(p, c);
    const LinkTable& tb = k_.table(p.leaf);
    if (tb.empty[3]) return direct + k_.cosineGather(p, c, true);  // no indirect links: the hemisphere
    // The strategy is chosen by the sample's first coordinate, rescaled after: the pixel's pairs
    // are stratified over the square, so each strategy's pairs stay stratified over it (drawn
    // from rng instead, each strategy took a random subset of the strata).
    if (c.u[0] < a_) {
      c.u[0] /= a_;
      return direct + hemisphere(p, tb, c);
    }
    c.u[0] = (c.u[0] - a_) / (1 - a_);
    return direct + link(p, tb, c);
  }

private:
  double mixture(double cosx, double pLink) const { return a_ * cosx / kPi + (1 - a_) * pLink; }

  // Whether the link strategy samples the element source s uniformly in area (direction
  // density P_j r^2 / (A_j cos_y)) rather than uniformly in its solid angle: where x is farther
  // from s's centre than lightAreaBeyond of its radii, as for the emitters (DirectLight). A
  // function of x and s alone, so both strategies agree on the density; the solid-angle sampler
  // that the pdf of a hemisphere hit needs costs more than the ray.
  bool byArea(const Vec3& x, const Element& s) const {
    if (!(far2_ > 0)) return false;
    const Polygon& q = s.poly;
    Vec3 m(0.0);
    for (int i = 0; i < q.n; ++i) m += q.v[size_t(i)];
    m /= double(q.n);
    return glm::dot(x - m, x - m) > far2_ * q.radius2About(m);
  }

  // The link strategy's density of the direction to y (on the leaf `leaf`, seen at the cosine
  // cy): P_j / Omega_j for an element source j holding the leaf, P_j p_A(y) r^2 / cy for a
  // cluster source holding its patch (0 if no link carries y).
  double linkPdf(const GatherPoint& p, const LinkTable& tb, int leaf, const Vec3& y, SampleContext& c) const {
    const auto& el = k_.elements();
    if (const int e = k_.elementCarrier(tb, leaf); e >= 0) {
      const Element& s = el[size_t(tb.entries[size_t(e)].source)];
      if (byArea(p.x, s)) {
        const Vec3 d = y - p.x;
        const double r2 = glm::dot(d, d), cy = -glm::dot(d, s.normal) / std::sqrt(r2);
        return cy > 0 ? linkChoicePmf(tb, e, colour_) * r2 / (s.area * cy) : 0.0;
      }
      SolidAngleSampler local;
      const SolidAngleSampler& sa = k_.solidAngleSampler(p.x, tb.entries[size_t(e)].source, c, local);
      if (!sa.valid()) return 0;
      return linkChoicePmf(tb, e, colour_) / sa.solidAngle();
    }
    const ClusterTree& tree = k_.solution().clusters();
    const int patch = el[leaf].patch;
    for (int cl = tree.parentOfPatch(patch); cl >= 0; cl = tree.node(cl).parent) {
      const int e = tb.findSource(clusterRef(cl));
      if (e < 0) continue;
      const double P = k_.clusterPower(cl);
      if (!(P > 0)) return 0;
      const double pA = k_.clusterPatchWeight(patch) / (P * el[patch].area);
      const Vec3 d = y - p.x;
      const double r2 = glm::dot(d, d), cy = -glm::dot(d, el[patch].normal) / std::sqrt(r2);
      if (!(cy > 0)) return 0;
      return linkChoicePmf(tb, e, colour_) * pA * r2 / cy;
    }
    return 0;
  }

  RGB hemisphere(const GatherPoint& p, const LinkTable& tb, SampleContext& c) const {
    const auto& el = k_.elements();
    GatherKernel::CosineHit h;
    if (!k_.castCosine(p, c.u[0], c.u[1], c, h)) return RGB(0.0);
    const double cs = glm::dot(h.d, p.n);
    if (!(cs > 0)) return RGB(0.0);
    const int leaf = k_.locateLeaf(h.prim, h.y);
    return (el[leaf].L - el[leaf].Le) * (cs / mixture(cs, linkPdf(p, tb, leaf, h.y, c)));
  }

  RGB link(const GatherPoint& p, const LinkTable& tb, SampleContext& c) const {
    double pj = 0;
    const int j = chooseLink(tb, colour_, c, pj);
    if (j < 0 || !(pj > 0)) return RGB(0.0);
    const int source = tb.entries[j].source;
    if (isClusterRef(source)) {
      // A point by the cluster's area x (L - Le); its direction density is p_A r^2 / cy.
      double pA;
      const LinkSample s = sampleClusterTerm(k_, p, LinkTerm{source, false, 1.0, true}, c, true, pA);
      if (!s.ray) return RGB(0.0);
      const Vec3 d = s.y - p.x;
      const double r2 = glm::dot(d, d), r = std::sqrt(r2);
      const double cs = glm::dot(d, p.n) / r, cy = -glm::dot(d, s.ny) / r;
      const double pw = pA * r2 / cy;  // s.value = f / pw, f = (L - Le) cos
      return k_.shadowed(p.x, p.n, s.y, s.ny, s.value * (pw / mixture(cs, pj * pw)), c);
    }
    const Element& s = k_.elements()[size_t(source)];
    if (byArea(p.x, s)) {
      const Vec3 y = s.poly.sampleUniform(c.u[0], c.u[1]);
      const Vec3 d = y - p.x;
      const double r2 = glm::dot(d, d), r = std::sqrt(r2);
      const double cs = glm::dot(d, p.n) / r, cy = -glm::dot(d, s.normal) / r;
      if (!(cs > 0 && cy > 0)) return RGB(0.0);
      const Element& leaf = k_.elements()[size_t(k_.locateLeaf(source, y))];
      const double pw = r2 / (s.area * cy);
      return k_.shadowed(p.x, p.n, y, s.normal, (leaf.L - leaf.Le) * (cs / mixture(cs, pj * pw)), c);
    }
    SolidAngleSampler local;
    const SolidAngleSampler& sa = k_.solidAngleSampler(p.x, source, c, local);
    if (!sa.valid()) return RGB(0.0);
    const Vec3 d = sa.sample(c.u[0], c.u[1]);
    const double cs = glm::dot(d, p.n);
    if (!(cs > 0)) return RGB(0.0);
    double dist;
    const RGB L = k_.sampleTerm(p.x, source, d, dist, true);
    if (!(dist > 0)) return RGB(0.0);
    const RGB value = L * (cs / mixture(cs, pj / sa.solidAngle()));
    return k_.shadowed(p.x, p.n, p.x + dist * d, k_.elements()[source].normal, value, c);
  }

  const GatherKernel& k_;
  DirectLight direct_;
  ColourMode colour_;
  double a_;
  double far2_;  ///< (lightAreaBeyond)^2, 0: always by solid angle
};

std::unique_ptr<IrradianceEstimator> make(const GatherKernel& k, const GatherOptions& o) {
  return std::make_unique<LinkMis>(k, o);
}
} // namespace

extern const EstimatorInfo kLinkMisEstimator = {
    "mis", "Emitters + links/hemisphere (MIS)", "new",
    "emitters as nee, then L~ - L~e by links (method B) and the cosine hemisphere, one-sample MIS with the "
    "balance heuristic (--mis-hemisphere)",
    false, true, make, nullptr, true};

} // namespace rg
