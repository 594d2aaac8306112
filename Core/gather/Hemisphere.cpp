// 2.1: cosine-weighted hemisphere sampling of L~ at the hit (paper Fig. 1). Noisy for small
// bright sources; no table, no shadow ray.
#include "gather/Estimator.h"

namespace rg {
namespace {
class Hemisphere final : public IrradianceEstimator {
public:
  explicit Hemisphere(const GatherKernel& k) : k_(k) {}
  RGB irradiance(const GatherPoint& p, SampleContext& c) const override { return k_.cosineGather(p, c, false); }

private:
  const GatherKernel& k_;
};
std::unique_ptr<IrradianceEstimator> make(const GatherKernel& k, const GatherOptions&) {
  return std::make_unique<Hemisphere>(k);
}
} // namespace

extern const EstimatorInfo kHemisphereEstimator = {
    "hemisphere", "Hemisphere (cosine)", "2.1", "cosine-weighted hemisphere, L~ at the hit", false, false, make, nullptr};

} // namespace rg
