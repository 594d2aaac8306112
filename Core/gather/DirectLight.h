#pragma once
// The emitters' part of the gather, integral L~e cos dw at x: one sample of each emitter patch
// with a shadow ray (all of them up to neeSumLimit, else one chosen by power), uniform in its
// solid angle, or uniform in its area when x is far from it (GatherOptions::lightAreaBeyond).
// Shared by next-event estimation (2.2) and the MIS estimator, which add their own estimates of
// the rest, L~ - L~e.
#include "gather/GatherKernel.h"

#include <memory>
#include <vector>

namespace rg {

class DirectLight {
public:
  /// areaBeyond: sample an emitter by area where x is farther from its centroid than this
  /// times its radius (0: always by solid angle).
  DirectLight(const GatherKernel& k, int neeSumLimit, double areaBeyond = 0);
  /// The estimate times `throughput` (applied before the shadow rays, which may be deferred).
  RGB estimate(const GatherPoint& p, SampleContext& c, const RGB& throughput = RGB(1.0)) const;

private:
  /// One sample of emitters_[i].
  RGB light(const GatherPoint& p, int i, double w, const RGB& throughput, bool strat, SampleContext& c) const;
  const GatherKernel& k_;
  std::vector<int> emitters_;          ///< patches with emission
  struct Shape {
    Vec3 centroid;
    double far2 = 0;           ///< (areaBeyond * radius)^2: by area beyond this squared distance
    double firstTriangle = 1;  ///< quads: area(v0 v1 v2) / area
    bool parallelogram = false;
  };
  std::vector<Shape> shapes_;          ///< per emitter patch, as emitters_
  std::unique_ptr<AliasTable> table_;  ///< emitters by power, when there are many
};

} // namespace rg
