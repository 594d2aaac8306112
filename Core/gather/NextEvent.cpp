// 2.2: next-event estimation (paper Fig. 2). L~ = L~e + (L~ - L~e): the emitters by one
// solid-angle sample each (all of them up to GatherOptions::neeSumLimit, else one chosen by
// power) with a shadow ray, plus a cosine hemisphere sample of L~ - L~e.
#include "gather/DirectLight.h"
#include "gather/Estimator.h"
#include "gather/Gather.h"
#include "gather/HemisphereGuide.h"
#include "radiosity/Radiosity.h"

namespace rg {
namespace {
class NextEvent final : public IrradianceEstimator {
public:
  NextEvent(const GatherKernel& k, const GatherOptions& o)
      : k_(k), direct_(k, o.neeSumLimit, o.lightAreaBeyond), bounces_(o.bounces), near2_(o.nearFactor * o.nearFactor),
        control_(o.controlTerms > 0), indirect_(o.indirectSamples), unbiased_(o.unbiased) {
    if (o.guide > 0) guide_ = std::make_unique<HemisphereGuide>(k, o.guide, o.guideCells, o.guideFloor, o.seed);
  }

  bool wantsCoverage() const override { return guide_ != nullptr; }
  void plan(const std::vector<float>& samplesPerLeaf) const override {
    if (guide_) guide_->plan(samplesPerLeaf);
  }

  int directionPairs() const override { return indirect_; }

  RGB irradiance(const GatherPoint& p, SampleContext& c) const override {
    RGB direct = direct_.estimate(p, c);
    if (bounces_ <= 1 && near2_ <= 0 && unbiased_ <= 0 && !control_ && !guide_ && indirect_ == 1)
      return direct + k_.cosineGather(p, c, true);
    // With control variates: + integral of g cos dw (exact) - pi g(y) at each hit, g constant
    // on the solid angle of each control link (GatherKernel::controlIntegral).
    const LinkTable* tb = control_ ? &k_.table(p.leaf) : nullptr;
    RGB cv(0.0);
    if (tb) {
      if (c.cache && c.cache->controlDone) {
        cv = c.cache->control;
      } else {
        cv = k_.controlIntegral(p, *tb);
        if (c.cache) {
          c.cache->control = cv;
          c.cache->controlDone = true;
        }
      }
    }
    if (indirect_ == 1 || !c.uh) return direct + cv + hemisphere(p, c.u[0], c.u[1], tb, c);
    // indirect_ hemisphere samples of L~ - L~e, each on its own stratum of the pixel's set,
    // against the one emitter sample: the emitters' part is the better stratified and the
    // cheaper, the hemisphere's the noisier (Final gather).
    RGB h(0.0);
    for (int m = 0; m < c.pairs; ++m) h += hemisphere(p, c.uh[2 * m], c.uh[2 * m + 1], tb, c);
    return direct + cv + h * (1.0 / c.pairs);
  }

private:
  // One hemisphere sample of L~ - L~e (pi times its radiance over the direction's density
  // relative to the cosine's) from the pair (u0, u1), through the leaf's guide if any: the
  // direction's density is then d * cos / pi, and every term it carries is divided by d.
  // With a control table tb, minus pi g at the hit.
  RGB hemisphere(const GatherPoint& p, double u0, double u1, const LinkTable* tb, SampleContext& c) const {
    double inv = 1.0;
    if (guide_) inv = 1.0 / guide_->grid(p.leaf, c.rays).sample(u0, u1);
    GatherPoint q;
    const bool hit = k_.traceCosine(p, u0, u1, c, q);
    RGB cv(0.0);
    if (tb) cv = k_.controlValue(*tb, hit ? q.leaf : -1) * (-kPi * inv);
    if (!hit) return cv;
    if (bounces_ > 1 || near2_ > 0 || unbiased_ > 0) {
      const Element& e = k_.elements()[q.leaf];
      if (bounces_ > 1) return cv + further(q, e.rho * inv, 2, 0, c);
      if (near(p, q, e)) return cv + further(q, e.rho * inv, 2, 1, c);
      return cv + readOrContinue(q, e, RGB(inv), 1, 0, c);
    }
    return cv + k_.indirectAt(q.leaf, q.x) * (kPi * inv);
  }

  // T pi (L - Le)(r) at a hit r on element e, reached with throughput T after `depth` bounces
  // (`extra` of them near ones): read from L~, or (GatherOptions::unbiased) with probability p
  // estimated by one more bounce with L~ as its control variate,
  //   T pi L~r (1 - 1/p) + further(r, T rho_r / p),
  // whose expectation is T pi (L - Le)(r) whatever L~ is. Unbiased recursively, since
  // further() reads its own last hit through here. p is P where the gather would have read L~,
  // and at least rho_r (max channel) at the hits of a continued path: there the weight rho_r / p
  // is at most 1, so the second moment shrinks by rho_r a bounce (with P alone it would grow
  // by rho_r^2 / P, without bound for P <= rho^2). A path continues kMaxUnbiasedBounces at most.
  RGB readOrContinue(const GatherPoint& r, const Element& e, const RGB& T, int depth, int extra,
                     SampleContext& c) const {
    const RGB read = T * k_.indirectAt(r.leaf, r.x) * kPi;
    if (unbiased_ <= 0 || depth >= GatherOptions::kMaxUnbiasedBounces) return read;
    const bool continued = depth > bounces_ + extra;
    const double p = continued ? std::max(unbiased_, std::min(1.0, e.rho.maxc())) : unbiased_;
    if (p < 1 && c.rng.uniform() >= p) return read;
    return read * (1.0 - 1.0 / p) + further(r, T * e.rho * (1.0 / p), depth + 1, extra, c);
  }

  // Whether the hit q, on element e, is close enough to p that L~ = e.L is read from too near
  // (GatherOptions::nearFactor).
  bool near(const GatherPoint& p, const GatherPoint& q, const Element& e) const {
    const Vec3 d = q.x - p.x;
    return near2_ > 0 && glm::dot(d, d) < near2_ * e.area;
  }

  // Bounce `depth` of `bounces_`: pi (L - Le) at q, estimated rather than read from L~ while
  // depth < bounces_. pi (L - Le)(q) = rho_q I(q), and I(q) is estimated again as nee does: its
  // emitters, then one cosine direction. Each bounce multiplies the radiosity solution's error
  // that reaches the image by rho. The returned value is scaled by the throughput T (the
  // product of the reflectances so far), which also scales the deferred shadow rays' values.
  // `extra` counts the bounces added because a hit was near.
  RGB further(const GatherPoint& q, const RGB& T, int depth, int extra, SampleContext& c) const {
    const auto& el = k_.elements();
    RGB sum = direct_.estimate(q, c, T);
    const double u1 = c.rng.uniform(), u2 = c.rng.uniform();  // fresh: c.u belongs to the first bounce
    GatherPoint r;
    if (!k_.traceCosine(q, u1, u2, c, r)) return sum;
    const Element& e = el[r.leaf];
    if (depth < bounces_) return sum + further(r, T * e.rho, depth + 1, extra, c);
    if (extra < GatherOptions::kMaxNearBounces && near(q, r, e))
      return sum + further(r, T * e.rho, depth + 1, extra + 1, c);
    return sum + readOrContinue(r, e, T, depth, extra, c);
  }

  const GatherKernel& k_;
  DirectLight direct_;
  int bounces_;
  double near2_;
  bool control_;
  int indirect_;
  double unbiased_;
  std::unique_ptr<HemisphereGuide> guide_;
};
std::unique_ptr<IrradianceEstimator> make(const GatherKernel& k, const GatherOptions& o) {
  return std::make_unique<NextEvent>(k, o);
}
} // namespace

extern const EstimatorInfo kNextEventEstimator = {
    "nee", "Next-event estimation", "2.2",
    "emitters by solid angle (all up to --nee-sum-limit, else one by power) + hemisphere for L~ - L~e",
    false, false, make, nullptr};

} // namespace rg
