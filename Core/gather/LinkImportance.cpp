// 2.4: link importance sampling (paper section 3). Step 1: choose a link j of the receiver and
// its ancestors with P_j ~ F_pj vis_pj L_j from the leaf's alias table (one pdf from the summed
// channels, or the balance heuristic over the three channels' pdfs). Step 2: estimate its term
// by method A-D, divided by P_j.
#include "gather/Estimator.h"
#include "gather/LinkMethods.h"
#include "gather/Gather.h"
#include "geometry/SolidAngle.h"
#include "radiosity/Cluster.h"

#include <algorithm>

namespace rg {
namespace {
class LinkImportance final : public IrradianceEstimator {
public:
  LinkImportance(const GatherKernel& k, const GatherOptions& o)
      : k_(k), method_(o.method), colour_(o.colour), maxRejection_(o.maxRejection), candidates_(o.linkCandidates) {}

  RGB irradiance(const GatherPoint& p, SampleContext& c) const override {
    const LinkTable& tb = k_.table(p.leaf);
    if (tb.empty[3]) return RGB(0.0);
    if (candidates_ > 0) return resampled(p, tb, c);
    double pj = 0;
    const int j = chooseLink(tb, colour_, c, pj);
    if (j < 0 || !(pj > 0)) return RGB(0.0);
    const auto& e = tb.entries[j];
    return estimateLink(k_, p, LinkTerm{e.source, e.full != 0, 1.0 / pj, true}, method_, maxRejection_, c);
  }

private:
  /// The share of the candidates' proposal that is uniform over the entries: it bounds each
  /// candidate's weight p^(j)/q(j) by 4 n p^(j), where the table gives an entry far less than
  /// its point contribution.
  static constexpr double kUniform = 0.25;

  /// The resampling target p^(j): the point contribution of entry j without its shadow, psa(x ->
  /// source) * vis_j * L_j summed over the channels (one Lambert contour, no ray). A cluster
  /// source has no polygon: pi times its table weight (the same units, F being psa / pi).
  double target(const GatherPoint& p, const LinkTable& tb, int j) const {
    const auto& e = tb.entries[size_t(j)];
    if (isClusterRef(e.source)) return kPi * e.pmf[3] * tb.P.sum();
    const Element& s = k_.elements()[size_t(e.source)];
    return projectedSolidAngle(p.x, p.n, s.poly) * double(e.vis) * s.L.sum();
  }

  /// Resampled importance sampling (Talbot, Cline and Egbert 2005): M candidates j_k drawn from
  /// q = (1 - u) * the table's pmf + u / n; one kept with probability w_k / sum w, w_k =
  /// p^(j_k) / q(j_k) (a one-slot reservoir, so nothing is stored); its term estimated by the
  /// method with weight sum(w) / (M p^(j)). Unbiased wherever p^ > 0 covers the terms: a
  /// source whose polygon is wholly below x's horizon has a zero term.
  RGB resampled(const GatherPoint& p, const LinkTable& tb, SampleContext& c) const {
    const int n = int(tb.entries.size());
    double sumW = 0, keptTarget = 0;
    int kept = -1;
    for (int k = 0; k < candidates_; ++k) {
      const double u = c.rng.uniform();
      int j;
      if (u < kUniform) {
        j = std::min(int(u / kUniform * n), n - 1);
      } else {
        double unused;
        j = tb.sample(colour_ == ColourMode::Sum ? 3 : chooseChannel(tb, c.rng.uniform()), (u - kUniform) / (1 - kUniform),
                      unused);
      }
      const double q = (1 - kUniform) * linkChoicePmf(tb, j, colour_) + kUniform / n;
      const double t = target(p, tb, j);
      if (!(t > 0) || !(q > 0)) continue;
      const double w = t / q;
      sumW += w;
      if (c.rng.uniform() * sumW < w) {
        kept = j;
        keptTarget = t;
      }
    }
    if (kept < 0) return RGB(0.0);
    const auto& e = tb.entries[size_t(kept)];
    return estimateLink(k_, p, LinkTerm{e.source, e.full != 0, sumW / (candidates_ * keptTarget), true}, method_,
                        maxRejection_, c);
  }

  const GatherKernel& k_;
  Method method_;
  ColourMode colour_;
  int maxRejection_;
  int candidates_;
};
std::unique_ptr<IrradianceEstimator> make(const GatherKernel& k, const GatherOptions& o) {
  return std::make_unique<LinkImportance>(k, o);
}
} // namespace

extern const EstimatorInfo kLinkEstimator = {
    "links", "Link importance sampling", "2.4",
    "choose a link j ~ F_j vis_j L_j, then method A (area), B (solid angle), C (cosine box) or D (analytic)", true,
    true, make, nullptr};

} // namespace rg
