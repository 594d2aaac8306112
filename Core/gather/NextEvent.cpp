// 2.2: next-event estimation (paper Fig. 2). L~ = L~e + (L~ - L~e): the emitters by one
// solid-angle sample each (all of them up to GatherOptions::neeSumLimit, else one chosen by
// power) with a shadow ray, plus a cosine hemisphere sample of L~ - L~e.
#include "gather/DirectLight.h"
#include "gather/Estimator.h"
#include "gather/Gather.h"
#include "radiosity/Radiosity.h"

namespace rg {
namespace {
class NextEvent final : public IrradianceEstimator {
public:
  NextEvent(const GatherKernel& k, const GatherOptions& o) : k_(k), direct_(k, o.neeSumLimit) {}

  RGB irradiance(const GatherPoint& p, SampleContext& c) const override {
    RGB direct = direct_.estimate(p, c);
    return direct + k_.cosineGather(p, c, true);
  }

private:
  const GatherKernel& k_;
  DirectLight direct_;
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
