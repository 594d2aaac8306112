#pragma once
// The emitters' part of the gather, integral L~e cos dw at x: one solid-angle sample of each
// emitter patch with a shadow ray (all of them up to neeSumLimit, else one chosen by power).
// Shared by next-event estimation (2.2) and the MIS estimator, which add their own estimates of
// the rest, L~ - L~e.
#include "gather/GatherKernel.h"

#include <memory>
#include <vector>

namespace rg {

class DirectLight {
public:
  DirectLight(const GatherKernel& k, int neeSumLimit);
  /// The estimate times `throughput` (applied before the shadow rays, which may be deferred).
  RGB estimate(const GatherPoint& p, SampleContext& c, const RGB& throughput = RGB(1.0)) const;

private:
  RGB light(const GatherPoint& p, int e, double w, const RGB& throughput, bool strat, SampleContext& c) const;
  const GatherKernel& k_;
  std::vector<int> emitters_;          ///< patches with emission
  std::unique_ptr<AliasTable> table_;  ///< emitters by power, when there are many
};

} // namespace rg
