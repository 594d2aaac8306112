// Source detail (RadiosityOptions::sourceDetail): what each receiver's links miss by carrying
// their sources' area-average radiance. A member of RadiositySolver, apart from Radiosity.cpp
// for length.
#include "radiosity/Radiosity.h"
#include "geometry/FormFactor.h"
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <cmath>
#include <vector>

namespace rg {

// For each element receiver e and each of its links from a subdivided element source s: the
// source's radiance as e's centroid sees it, the average of s's parts weighted by their point
// form factors there, less s's own (area-average) radiance, times the link's transport. The parts
// are s's leaves, but a part whose centroid lies beyond kSourceDetailFar of its radii from the
// receiver's centroid counts whole: across it the kernel varies by about an eighth, and the
// part's average radiance is its leaves' area average. (Cut at 4 radii, the Cornell box kept
// 0.645% of bias floor against Mitsuba; at 8, 0.561%; at 16, 0.546%; never cut, 0.544%, for 1.4x
// the time of 16.) A link whose detail would pass kSourceDetailTrust of the source's radiance
// (channels summed) keeps the average: there the radiance varies over a band narrower than the
// receiver, whose centroid cannot stand for it (RadiosityStability.GrazingEmitter, a lamp strip
// 1e-3 wide lighting the wall below it at grazing: with every link's detail the closed box's
// balance was 1.8% low, without any 0.7% high, with this rule 0.2% high). Sources with one
// radiance everywhere (a lamp) add nothing. Occlusion is not weighed: a partly visible link keeps
// the unoccluded weights (a ray to each part changed the result by less than 0.02%).
// Receivers are independent, so the result does not depend on the thread count.
void RadiositySolver::computeSourceDetail() {
  const auto& el = sol_.elements_;
  const int ne = static_cast<int>(el.size());
  detailR_.assign(size_t(ne), RGB(0.0));
  detailE_.assign(size_t(ne), RGB(0.0));
  constexpr double far = RadiosityOptions::kSourceDetailFar, trust = RadiosityOptions::kSourceDetailTrust;
  tbb::parallel_for(tbb::blocked_range<int>(0, ne, 64), [&](const tbb::blocked_range<int>& range) {
    std::vector<int32_t> stack;
    for (int e = range.begin(); e < range.end(); ++e) {
      const int b = sol_.linkOffset_[size_t(e)], end = sol_.linkOffset_[size_t(e) + 1];
      if (b == end) continue;
      const Element& r = el[size_t(e)];
      const Vec3 x = r.poly.centroid();
      RGB dR(0.0), dE(0.0);
      for (int i = b; i < end; ++i) {
        const Link& l = sol_.links_[size_t(i)];
        if (l.fromCluster() || !(l.transport() > 0)) continue;
        const Element& s = el[size_t(l.source)];
        if (s.firstChild < 0) continue;
        RGB sum(0.0);
        double wsum = 0;
        stack.assign(1, l.source);
        while (!stack.empty()) {
          const Element& q = el[size_t(stack.back())];
          stack.pop_back();
          if (q.firstChild >= 0) {
            const Vec3 c = q.poly.centroid();
            if (glm::dot(c - x, c - x) < far * far * q.poly.radius2About(c)) {
              for (int k = 0; k < 4; ++k) stack.push_back(q.firstChild + k);
              continue;
            }
          }
          const double w = formFactorPointPolygon(x, r.normal, q.poly);
          if (w > 0) {
            wsum += w;
            sum += q.L * w;
          }
        }
        if (!(wsum > 0)) continue;
        const RGB d = sum / wsum - s.L;
        if (!(std::abs(d.sum()) <= trust * s.L.sum())) continue;
        (s.Le.maxc() > 0 ? dE : dR) += d * l.transport();
      }
      detailR_[size_t(e)] = dR;
      detailE_[size_t(e)] = dE;
    }
  });
}

}  // namespace rg
