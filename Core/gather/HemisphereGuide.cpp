#include "gather/HemisphereGuide.h"
#include "radiosity/Solution.h"

#include <algorithm>
#include <cmath>

namespace rg {

HemisphereGuide::HemisphereGuide(const GatherKernel& k, double raysPerSample, int maxCells, double floor,
                                 uint64_t seed)
    : k_(k), raysPerSample_(raysPerSample), maxCells_(maxCells), floor_(floor), seed_(seed) {
  const size_t n = k.elements().size();
  grids_.resize(n);
  once_.reset(new std::once_flag[n]);
  ready_.reset(new std::atomic<bool>[n]);
  for (size_t i = 0; i < n; ++i) ready_[i].store(false, std::memory_order_relaxed);
}

HemisphereGuide::~HemisphereGuide() = default;

void HemisphereGuide::plan(const std::vector<float>& samplesPerLeaf) const {
  const auto& el = k_.elements();
  std::vector<double> expected(el.size(), 0.0);
  for (size_t i = 0; i < samplesPerLeaf.size() && i < el.size(); ++i)
    if (samplesPerLeaf[i] > 0)
      for (int e = int(i); e >= 0; e = el[size_t(e)].parent) expected[size_t(e)] += samplesPerLeaf[i];
  const double full = double(kMinRaysPerCell) * maxCells_ * maxCells_;
  budget_.assign(el.size(), 0.f);
  region_.assign(el.size(), -1);
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    int r = int(i);
    while (raysPerSample_ * expected[size_t(r)] < full && el[size_t(r)].parent >= 0) r = el[size_t(r)].parent;
    region_[i] = r;
    budget_[size_t(r)] = static_cast<float>(raysPerSample_ * expected[size_t(r)]);
  }
}

const PiecewiseConstant2D& HemisphereGuide::grid(int leaf, RayCounts& rays) const {
  const int r = region(leaf);
  if (!ready_[size_t(r)].load(std::memory_order_acquire)) {
    std::call_once(once_[size_t(r)], [&] { build(r, rays); });
    ready_[size_t(r)].store(true, std::memory_order_release);
  }
  return grids_[size_t(r)];
}

void HemisphereGuide::build(int region, RayCounts& rays) const {
  const Element& e = k_.elements()[size_t(region)];
  Rng rng(hashCombine(seed_ ^ 0x6a09e667f3bcc909ULL, uint64_t(region)), 0x3c6ef372u);
  RayCounts own;  // traceCosine counts hemisphere rays: these go to rays.guide
  SampleContext c(rng, own);
  // The grid: as many cells per side (up to maxCells_) as the budget gives kMinRaysPerCell
  // each, and up to kMaxRaysPerCell rays a cell.
  int n = maxCells_, m = kMaxRaysPerCell;
  if (!budget_.empty()) {
    const double b = budget_[size_t(region)];
    // (clamped as doubles: a budget can exceed an int's range)
    n = static_cast<int>(std::min(double(maxCells_), std::sqrt(b / kMinRaysPerCell)));
    if (n < kMinCells) return;  // the cosine hemisphere (an empty grid)
    m = static_cast<int>(std::clamp(b / (double(n) * n), double(kMinRaysPerCell), double(kMaxRaysPerCell)));
  }
  // Each cell's value: the mean of sum-of-channels L~ - L~e over m rays into the cell, from
  // points spread over the region (a rank-1 lattice on the element's square, shifted at random
  // per cell), so that it is the region's average.
  std::vector<double> w(size_t(n) * n, 0.0);
  GatherPoint p;
  p.n = e.normal;
  p.leaf = region;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      double sum = 0;
      const double o0 = rng.uniform(), o1 = rng.uniform();
      for (int s = 0; s < m; ++s) {
        double a = (s + o0) / m, b = o1 + 0.6180339887498949 * s;
        a -= std::floor(a);
        b -= std::floor(b);
        p.x = e.poly.sampleUniform(a, b, k_.firstTriangle(region));
        GatherPoint q;
        if (!k_.traceCosine(p, (row + rng.uniform()) / n, (col + rng.uniform()) / n, c, q)) continue;
        const Element& h = k_.elements()[size_t(q.leaf)];
        const RGB L = h.L - h.Le;
        sum += std::max(0.0, L.r + L.g + L.b);
      }
      w[size_t(row) * n + col] = sum / m;
    }
  // Each cell's value blurred with its 8 neighbours' (weights 4, 2, 1), which lowers the noise
  // of cells measured by few rays (the square's neighbours are the hemisphere's). Measured at
  // 256^2, 256 spp: the Cornell box's noise 1.76% without, 1.55% with, 1.58% blurred twice.
  std::vector<double> d(w.size(), 0.0);
  double total = 0;
  for (int row = 0; row < n; ++row)
    for (int col = 0; col < n; ++col) {
      double acc = 0, wsum = 0;
      for (int dr = -1; dr <= 1; ++dr)
        for (int dc = -1; dc <= 1; ++dc) {
          const int rr = row + dr, cc = col + dc;
          if (rr < 0 || cc < 0 || rr >= n || cc >= n) continue;
          const double k = (dr == 0 ? 2 : 1) * (dc == 0 ? 2 : 1);
          acc += k * w[size_t(rr) * n + cc];
          wsum += k;
        }
      d[size_t(row) * n + col] = acc / wsum;
      total += acc / wsum;
    }
  // density = floor + (1 - floor) * value / mean(value): mean 1, at least floor everywhere
  // (all zero: the cosine hemisphere).
  const double mean = total / (double(n) * n);
  if (mean > 0)
    for (double& v : d) v = floor_ + (1 - floor_) * v / mean;
  grids_[size_t(region)] = PiecewiseConstant2D(n, d);
  rays.guide += own.hemisphere;
}

} // namespace rg
