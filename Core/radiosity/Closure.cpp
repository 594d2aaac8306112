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
#include <cmath>
#include <limits>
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
// evaluated piece by piece.) Each leaf takes one quadrature rule for all its sources that are
// not near (ReceiverFormFactors::tierFor): few points where every source is far, and the same
// rule for all keeps a closed scene's sum at 1.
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
  std::vector<PreparedSource> patchSource;
  patchSource.reserve(size_t(stats_.patches));
  for (int p = 0; p < stats_.patches; ++p) patchSource.emplace_back(el[size_t(p)].poly);
  struct Scratch {
    std::vector<Piece> pieces;
    std::vector<int32_t> key;
    std::vector<double> ratio;
    std::vector<char> whole;
    std::vector<std::pair<int32_t, double>> added;
  };
  tbb::enumerable_thread_specific<Scratch> scratch;
  auto leaves = [&](const tbb::blocked_range<int>& range) {
    Scratch& sc = scratch.local();
    std::vector<Piece>& pieces = sc.pieces;
    for (int e = range.begin(); e < range.end(); ++e) {
      const Element& leaf = el[size_t(e)];
      if (!leaf.isLeaf() || leaf.parent < 0) continue;  // a patch's links are its own
      pieces.clear();
      for (int a = e; a >= 0; a = el[size_t(a)].parent)
        for (int i = sol_.linkOffset_[size_t(a)]; i < sol_.linkOffset_[size_t(a) + 1]; ++i)
          if (!sol_.links_[size_t(i)].fromCluster()) pieces.push_back({el[size_t(sol_.links_[size_t(i)].source)].patch, i});
      std::sort(pieces.begin(), pieces.end(),
                [](const Piece& x, const Piece& y) { return x.patch != y.patch ? x.patch < y.patch : x.link < y.link; });
      // A run of pieces from one source patch is evaluated as the patch when it tiles the patch
      // whole, else piece by piece (keys: p for patch p, -1 - s for element s). The leaf takes one
      // rule for all (ReceiverFormFactors::tierFor, from the nearest source that is not near): the
      // values kept from an earlier solve hold, with the nearest ratio they saw, unless the new
      // sources call for another tier, when all are evaluated afresh.
      std::optional<ReceiverFormFactors> ff;  // prepared at the first pair not in the cache
      auto prepared = [&]() -> const ReceiverFormFactors& {
        if (!ff) ff.emplace(leaf.poly, opt_.quadOrder);
        return *ff;
      };
      auto whole = [&](size_t i, size_t j) {
        double area = 0;
        for (size_t k = i; k < j; ++k) area += el[size_t(sol_.links_[size_t(pieces[k].link)].source)].area;
        const double pa = el[size_t(pieces[i].patch)].area;
        return std::abs(area - pa) <= 1e-9 * pa;
      };
      static const std::vector<std::pair<int32_t, double>> none;
      const bool hadCache = size_t(e) < ownFF_.size() && ownFF_[size_t(e)].tier != kNoTier;
      const auto& kept = hadCache ? ownFF_[size_t(e)].values : none;
      auto inKept = [&](int32_t key) {
        auto it = std::lower_bound(kept.begin(), kept.end(), std::make_pair(key, -1.0));
        return it != kept.end() && it->first == key ? &it->second : nullptr;
      };
      // Per piece: its polygon's key and ratio (a whole run's at its first piece; NaN: not
      // measured, the value is kept).
      sc.key.assign(pieces.size(), 0);
      sc.ratio.assign(pieces.size(), std::numeric_limits<double>::quiet_NaN());
      sc.whole.assign(pieces.size(), 0);
      auto sourceOf = [&](size_t k) {
        return sc.key[k] >= 0 ? patchSource[size_t(sc.key[k])] : PreparedSource(el[size_t(-1 - sc.key[k])].poly);
      };
      double nearest = hadCache ? ownFF_[size_t(e)].nearest : HUGE_VAL;
      auto measure = [&](size_t k) {
        sc.ratio[k] = prepared().ratio(sourceOf(k));
        if (sc.ratio[k] >= ReceiverFormFactors::kNearRatio) nearest = std::min(nearest, sc.ratio[k]);
      };
      for (size_t i = 0; i < pieces.size();) {
        size_t j = i;
        while (j < pieces.size() && pieces[j].patch == pieces[i].patch) ++j;
        const bool w = whole(i, j);
        sc.whole[i] = w;
        for (size_t k = i; k < (w ? i + 1 : j); ++k) {
          sc.key[k] = w ? pieces[i].patch : -1 - sol_.links_[size_t(pieces[k].link)].source;
          if (!inKept(sc.key[k])) measure(k);
        }
        i = j;
      }
      const auto tier = ReceiverFormFactors::tierFor(nearest);
      const bool cached = hadCache && ownFF_[size_t(e)].tier == uint8_t(tier);
      sc.added.clear();  // (another tier than the kept values': every value afresh)
      auto own = [&](size_t k) {
        if (cached)
          if (const double* v = inKept(sc.key[k])) return *v;
        const PreparedSource src = sourceOf(k);
        if (std::isnan(sc.ratio[k])) sc.ratio[k] = prepared().ratio(src);
        const double o = prepared().to(src, sc.ratio[k], tier);
        sc.added.emplace_back(sc.key[k], o);
        return o;
      };
      double hier = 0, ownSum = 0, num[2] = {0, 0}, den[2] = {0, 0};  // unweighted; weighted, per group
      for (size_t i = 0; i < pieces.size();) {
        size_t j = i;
        double f = 0, fv = 0;
        for (; j < pieces.size() && pieces[j].patch == pieces[i].patch; ++j) {
          const Link& l = sol_.links_[size_t(pieces[j].link)];
          f += l.F;
          fv += l.transport();
        }
        const Element& patch = el[size_t(pieces[i].patch)];
        const int g = patch.Le.maxc() > 0;  // the group: emitting sources or the others
        hier += f;
        if (sc.whole[i]) {
          const double o = own(i);
          const double w = lit ? patch.L.sum() : 1.0;
          ownSum += o;
          if (f > 0) {
            num[g] += w * o * (fv / f);
            den[g] += w * fv;
          }
        } else {
          for (size_t k = i; k < j; ++k) {
            const Link& l = sol_.links_[size_t(pieces[k].link)];
            const double o = own(k);
            const double w = lit ? el[size_t(l.source)].L.sum() : 1.0;
            ownSum += o;
            num[g] += w * o * double(l.vis);
            den[g] += w * l.transport();
          }
        }
        i = j;
      }
      if (keep && !sc.added.empty()) {
        OwnFormFactors& store = ownFF_[size_t(e)];
        if (!cached) store.values.clear();  // another tier's
        store.values.insert(store.values.end(), sc.added.begin(), sc.added.end());
        std::sort(store.values.begin(), store.values.end());
        store.tier = uint8_t(tier);
        store.nearest = nearest;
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
