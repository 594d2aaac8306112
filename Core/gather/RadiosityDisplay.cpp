// 2.5: the radiosity solution itself, as a display: constant per leaf element (flat), or
// interpolated from the radiance averaged (area-weighted) at the vertices shared by the leaves
// of one input face (Gouraud). They return L, not an estimate of I, and cast no ray.
#include "gather/Estimator.h"
#include "radiosity/Radiosity.h"
#include "geometry/RayScene.h"

#include <algorithm>

namespace rg {
namespace {
class Flat final : public RadianceDisplay {
public:
  explicit Flat(const GatherKernel& k) : k_(k) {}
  RGB radiance(const GatherPoint& p) const override { return k_.elements()[p.leaf].L; }

private:
  const GatherKernel& k_;
};

class Gouraud final : public RadianceDisplay {
public:
  explicit Gouraud(const GatherKernel& k) : k_(k) { build(); }

  RGB radiance(const GatherPoint& p) const override {
    const Element& e = k_.elements()[p.leaf];
    const Polygon& poly = e.poly;
    const Vec3& x = p.x;
    const auto& c = cornerL_[p.leaf];
    if (poly.n == 3) {
      double a = poly.area();
      if (!(a > 0)) return e.L;
      double w0 = glm::dot(glm::cross(poly.v[1] - x, poly.v[2] - x), e.normal) * 0.5 / a;
      double w1 = glm::dot(glm::cross(poly.v[2] - x, poly.v[0] - x), e.normal) * 0.5 / a;
      double w2 = 1 - w0 - w1;
      return c[0] * w0 + c[1] * w1 + c[2] * w2;
    }
    // Inverse bilinear map by Newton's method in the element's plane.
    Vec3 t, b;
    makeFrame(e.normal, t, b);
    auto P2 = [&](const Vec3& v) { return glm::dvec2(glm::dot(v - poly.v[0], t), glm::dot(v - poly.v[0], b)); };
    double u, v;
    inverseBilinear(P2(poly.v[1]), P2(poly.v[2]), P2(poly.v[3]), P2(x), u, v);
    u = std::clamp(u, 0.0, 1.0);
    v = std::clamp(v, 0.0, 1.0);
    return c[0] * ((1 - u) * (1 - v)) + c[1] * (u * (1 - v)) + c[2] * (u * v) + c[3] * ((1 - u) * v);
  }

private:
  void build() { cornerL_ = k_.cornerRadiance(false); }

  const GatherKernel& k_;
  std::vector<std::array<RGB, 4>> cornerL_;  ///< radiance at each leaf corner
};

std::unique_ptr<RadianceDisplay> makeFlat(const GatherKernel& k, const GatherOptions&) {
  return std::make_unique<Flat>(k);
}
std::unique_ptr<RadianceDisplay> makeGouraud(const GatherKernel& k, const GatherOptions&) {
  return std::make_unique<Gouraud>(k);
}
} // namespace

extern const EstimatorInfo kFlatDisplay = {
    "flat", "Radiosity (flat)", "2.5", "the radiosity solution, constant per element", false, false, nullptr,
    makeFlat};
extern const EstimatorInfo kGouraudDisplay = {
    "gouraud", "Radiosity (Gouraud)", "2.5", "the radiosity solution, interpolated from vertex averages", false,
    false, nullptr, makeGouraud};

} // namespace rg
