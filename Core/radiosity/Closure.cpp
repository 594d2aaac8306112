// The closure correction of the hierarchical solver (RadiosityOptions::closure): each leaf's
// own closure over its hierarchical one, and the measure of that work. Members of
// RadiositySolver, apart from Radiosity.cpp for length.
#include "radiosity/Radiosity.h"
#include "Error.h"
#include "geometry/FormFactor.h"
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <chrono>
#include <optional>

namespace rg {

// The closure scale of each leaf. Over the element-source links of the leaf and its ancestors,
// the leaf's own closure is the sum of their form factors evaluated on the leaf itself (same
// quadrature as its own links, unoccluded); the hierarchical one is the sum of the links' own
// form factors. In a closed scene seen without occlusion the own closure is 1 at every leaf.
// One factor scales all the leaf's element sources, so the sums are weighted by what each source
// patch brings, its radiance (channels summed) times its visibility over the links to it, from
// the current solution: where a bright source dominates (a lamp seen edge-on in a corner) its
// own correction dominates, and in a uniform furnace the factor is the plain closure ratio.
// (Without any radiance yet, before the first solve, the weights are 1.)
// The sources of those links tile each source patch they come from (refinement splits a link's
// receiver or its source), and the point form factor is additive over a polygon's pieces, so a
// patch tiled whole is evaluated once, as a patch: the cost is leaves x source patches, not
// leaves x links. (A patch tiled only in part, where cluster-receiver links carry the rest, is
// evaluated piece by piece.)
void RadiositySolver::computeClosure(bool keep) {
  const auto t0 = std::chrono::steady_clock::now();
  closureR_.clear();
  closureE_.clear();
  stats_.closureMin = stats_.closureMax = 1;
  const auto& el = sol_.elements_;
  const int ne = static_cast<int>(el.size());
  bool lit = false;
  for (int p = 0; p < stats_.patches && !lit; ++p) lit = el[size_t(p)].L.sum() > 0;
  std::vector<double> scale[2] = {std::vector<double>(size_t(ne), 1.0), std::vector<double>(size_t(ne), 1.0)};
  std::vector<double> raw(size_t(ne), 1.0);
  struct Piece {
    int patch, link;
  };
  if (keep) ownFF_.resize(size_t(ne));
  struct Scratch {
    std::vector<Piece> pieces;
    std::vector<std::pair<int32_t, double>> added;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  auto leaves = [&](const tbb::blocked_range<int>& range) {
    Scratch& sc = scratch.local();
    std::vector<Piece>& pieces = sc.pieces;
    for (int e = range.begin(); e < range.end(); ++e) {
      const Element& leaf = el[size_t(e)];
      if (!leaf.isLeaf() || leaf.parent < 0) continue;  // a patch's links are its own
      // F(leaf -> source polygon), from the cache or evaluated (and then added to it).
      std::optional<ReceiverFormFactors> ownFF;  // prepared at the first pair not in the cache
      static const std::vector<std::pair<int32_t, double>> none;
      const auto& cache = size_t(e) < ownFF_.size() ? ownFF_[size_t(e)] : none;
      sc.added.clear();
      auto own = [&](int32_t key, const Polygon& source) {
        auto it = std::lower_bound(cache.begin(), cache.end(), std::make_pair(key, -1.0));
        if (it != cache.end() && it->first == key) return it->second;
        if (!ownFF) ownFF.emplace(leaf.poly, opt_.quadOrder);
        const double o = ownFF->to(source);
        sc.added.emplace_back(key, o);
        return o;
      };
      pieces.clear();
      for (int a = e; a >= 0; a = el[size_t(a)].parent)
        for (int i = sol_.linkOffset_[size_t(a)]; i < sol_.linkOffset_[size_t(a) + 1]; ++i)
          if (!sol_.links_[size_t(i)].fromCluster()) pieces.push_back({el[size_t(sol_.links_[size_t(i)].source)].patch, i});
      std::sort(pieces.begin(), pieces.end(),
                [](const Piece& x, const Piece& y) { return x.patch != y.patch ? x.patch < y.patch : x.link < y.link; });
      double hier = 0, ownSum = 0, num[2] = {0, 0}, den[2] = {0, 0};  // unweighted; weighted, per group
      for (size_t i = 0; i < pieces.size();) {
        size_t j = i;
        double area = 0, f = 0, fv = 0;
        for (; j < pieces.size() && pieces[j].patch == pieces[i].patch; ++j) {
          const Link& l = sol_.links_[size_t(pieces[j].link)];
          area += el[size_t(l.source)].area;
          f += l.F;
          fv += l.transport();
        }
        const Element& patch = el[size_t(pieces[i].patch)];
        const int g = patch.Le.maxc() > 0;  // the group: emitting sources or the others
        hier += f;
        if (std::abs(area - patch.area) <= 1e-9 * patch.area) {
          const double o = own(pieces[i].patch, patch.poly);
          const double w = lit ? patch.L.sum() : 1.0;
          ownSum += o;
          if (f > 0) {
            num[g] += w * o * (fv / f);
            den[g] += w * fv;
          }
        } else {
          for (size_t k = i; k < j; ++k) {
            const Link& l = sol_.links_[size_t(pieces[k].link)];
            const double o = own(-1 - l.source, el[size_t(l.source)].poly);
            const double w = lit ? el[size_t(l.source)].L.sum() : 1.0;
            ownSum += o;
            num[g] += w * o * double(l.vis);
            den[g] += w * l.transport();
          }
        }
        i = j;
      }
      if (keep && !sc.added.empty()) {
        auto& kept = ownFF_[size_t(e)];
        kept.insert(kept.end(), sc.added.begin(), sc.added.end());
        std::sort(kept.begin(), kept.end());
      }
      if (hier > 0 && ownSum > 0) raw[size_t(e)] = hier / ownSum;
      for (int g = 0; g < 2; ++g)
        if (den[g] > 0 && num[g] > 0) scale[g][size_t(e)] = num[g] / den[g];
    }
  };
  // In blocks of elements, with the progress callback (and so an abort) between them: at
  // office3's scale this is minutes of work.
  const double fraction = lastFraction_;
  const int block = 16384;
  for (int b0 = 0; b0 < ne; b0 += block) {
    if (b0 > 0 && !report(fraction, "closure")) throw Error("radiosity: aborted", ErrorKind::Aborted);
    tbb::parallel_for(tbb::blocked_range<int>(b0, std::min(ne, b0 + block), 64), leaves);
  }
  for (int e = 0; e < ne; ++e)
    if (el[size_t(e)].isLeaf()) {
      stats_.closureMin = std::min(stats_.closureMin, raw[size_t(e)]);
      stats_.closureMax = std::max(stats_.closureMax, raw[size_t(e)]);
    }
  if (opt_.closure == RadiosityOptions::Closure::On) {
    closureR_ = std::move(scale[0]);
    closureE_ = std::move(scale[1]);
  }
  stats_.timeClosure += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

size_t RadiositySolver::closurePieces() const {
  const auto& el = sol_.elements_;
  std::vector<size_t> chain(el.size(), 0);
  size_t total = 0;
  for (size_t e = 0; e < el.size(); ++e) {  // parents come before their children
    size_t own = 0;
    for (int i = sol_.linkOffset_[e]; i < sol_.linkOffset_[e + 1]; ++i) own += !sol_.links_[size_t(i)].fromCluster();
    chain[e] = own + (el[e].parent >= 0 ? chain[size_t(el[e].parent)] : 0);
    if (el[e].isLeaf() && el[e].parent >= 0) total += chain[e];
  }
  return total;
}

} // namespace rg
