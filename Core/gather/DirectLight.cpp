#include "gather/DirectLight.h"
#include "radiosity/Radiosity.h"

namespace rg {

DirectLight::DirectLight(const GatherKernel& k, int neeSumLimit) : k_(k) {
  const auto& el = k.elements();
  std::vector<double> power;
  for (int p = 0; p < k.patches(); ++p)
    if (!el[p].Le.isBlack()) {
      emitters_.push_back(p);
      power.push_back(el[p].Le.sum() * el[p].area);
    }
  if (int(emitters_.size()) > neeSumLimit) table_ = std::make_unique<AliasTable>(power);
}

RGB DirectLight::estimate(const GatherPoint& p, SampleContext& c, const RGB& throughput) const {
  // The sample's stratified light pair, if it has one, serves this point's emitters (each
  // emitter's integral is a separate one, so they may share it); deeper points draw fresh.
  const bool strat = c.light;
  c.light = false;
  RGB direct(0.0);
  if (table_) {
    double pe = 0;
    int k = table_->sample(c.rng.uniform(), &pe);
    if (k >= 0 && pe > 0) direct = light(p, emitters_[k], 1.0 / pe, throughput, strat, c);
  } else {
    for (int e : emitters_) direct += light(p, e, 1.0, throughput, strat, c);
  }
  return direct;
}

// One solid-angle sample of emitter patch e's Le, weighted by w, with its shadow ray.
RGB DirectLight::light(const GatherPoint& p, int e, double w, const RGB& throughput, bool strat,
                       SampleContext& c) const {
  const Element& em = k_.elements()[e];
  SolidAngleSampler sa(p.x, em.poly);
  if (!sa.valid()) return RGB(0.0);
  const double u1 = strat ? c.ul[0] : c.rng.uniform(), u2 = strat ? c.ul[1] : c.rng.uniform();
  Vec3 d = sa.sample(u1, u2);
  double cs = glm::dot(d, p.n);
  if (cs <= 0) return RGB(0.0);
  double t = planeDistance(p.x, d, em.poly, em.normal);
  if (!(t > 0)) return RGB(0.0);
  return k_.shadowed(p.x, p.n, p.x + t * d, em.normal, em.Le * throughput * (w * sa.solidAngle() * cs), c);
}

} // namespace rg
