#include "gather/DirectLight.h"
#include "radiosity/Radiosity.h"

#include <algorithm>
#include <limits>

namespace rg {

DirectLight::DirectLight(const GatherKernel& k, int neeSumLimit, double areaBeyond) : k_(k) {
  const auto& el = k.elements();
  std::vector<double> power;
  for (int p = 0; p < k.patches(); ++p)
    if (!el[p].Le.isBlack()) {
      emitters_.push_back(p);
      power.push_back(el[p].Le.sum() * el[p].area);
      Shape& sh = shapes_.emplace_back();
      const Polygon& poly = el[p].poly;
      sh.centroid = poly.centroid();
      const double r2 = poly.radius2About(sh.centroid);
      sh.far2 = areaBeyond > 0 ? areaBeyond * areaBeyond * r2 : std::numeric_limits<double>::infinity();
      sh.firstTriangle = k.firstTriangle(p);
      if (poly.n == 4) {
        const Vec3 gap = poly.v[2] - (poly.v[1] + poly.v[3] - poly.v[0]);
        sh.parallelogram = glm::dot(gap, gap) <= 1e-18 * r2;
      }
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
    if (k >= 0 && pe > 0) direct = light(p, k, 1.0 / pe, throughput, strat, c);
  } else {
    for (int i = 0; i < int(emitters_.size()); ++i) direct += light(p, i, 1.0, throughput, strat, c);
  }
  return direct;
}

// One sample of emitter i's Le, weighted by w, with its shadow ray: uniform in its solid
// angle, or, far from it, uniform in its area (the solid-angle samplers cost more than a ray;
// from afar the two densities differ little over the patch).
RGB DirectLight::light(const GatherPoint& p, int i, double w, const RGB& throughput, bool strat,
                       SampleContext& c) const {
  const Element& em = k_.elements()[size_t(emitters_[size_t(i)])];
  const Shape& sh = shapes_[size_t(i)];
  const Vec3 dc = sh.centroid - p.x;
  if (glm::dot(dc, dc) > sh.far2) {
    const double u1 = strat ? c.ul[0] : c.rng.uniform(), u2 = strat ? c.ul[1] : c.rng.uniform();
    // A parallelogram maps the stratified pair onto itself linearly, keeping its strata.
    const Polygon& q = em.poly;
    const Vec3 y = sh.parallelogram ? q.v[0] + u1 * (q.v[1] - q.v[0]) + u2 * (q.v[3] - q.v[0])
                                    : q.sampleUniform(u1, u2, sh.firstTriangle);
    const Vec3 d = y - p.x;
    const double r2 = glm::dot(d, d);
    const double cx = glm::dot(d, p.n), cy = -glm::dot(d, em.normal);
    if (!(cx > 0 && cy > 0 && r2 > 0)) return RGB(0.0);
    // Le cos_x cos_y / r^2 over the density 1/A
    return k_.shadowed(p.x, p.n, y, em.normal, em.Le * throughput * (w * em.area * cx * cy / (r2 * r2)), c);
  }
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
