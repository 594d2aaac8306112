#pragma once
// Radiosity-guided hemisphere sampling (nee's sample of L~ - L~e, GatherOptions::guide). The
// cosine-weighted hemisphere is the concentric map of the unit square; per receiving leaf, a
// piecewise-constant density on that square, proportional to a floor plus the indirect radiance
// L~ - L~e seen in each cell, replaces the uniform one. Each cell's value is measured once, by
// rays from points spread over the leaf (so occlusion is in it, as the link tables' averaged
// visibility is not), and the grid is built lazily, once per leaf, shared by all threads, from
// a random stream of the leaf's own: deterministic for a seed whatever the thread count.
// The sample's weight is pi (L~ - L~e) / d, with d >= floor: bounded, so no fireflies.
#include "gather/GatherKernel.h"
#include "sampling/PiecewiseConstant2D.h"

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

namespace rg {

class HemisphereGuide {
public:
  /// raysPerSample: the rays spent on a leaf's grid per gather sample expected there (plan());
  /// maxCells: the most cells per side (a grid of at most 16 rays per cell); floor: the share
  /// of the density spread evenly (0 < floor <= 1; the weight is at most 1/floor times the
  /// cosine sample's).
  HemisphereGuide(const GatherKernel& k, double raysPerSample, int maxCells, double floor, uint64_t seed);
  ~HemisphereGuide();
  /// Sets the guides' regions and ray budgets from the gather samples expected per leaf. A
  /// leaf's region is the leaf itself, or its lowest ancestor whose leaves expect enough samples
  /// for a full grid: the leaves of little coverage share one grid, measured over their common
  /// ancestor. Without a plan every leaf has a full grid of its own.
  void plan(const std::vector<float>& samplesPerLeaf) const;
  /// The element whose grid leaf uses.
  int region(int leaf) const { return region_.empty() || region_[size_t(leaf)] < 0 ? leaf : region_[size_t(leaf)]; }
  /// The leaf's grid (its region's); its rays are counted in `rays` (of the sample that first needs it). A
  /// grid of no cells is the uniform density (the cosine hemisphere).
  const PiecewiseConstant2D& grid(int leaf, RayCounts& rays) const;
  /// Rays per cell; a grid of fewer than kMinCells x kMinCells cells is not built (the cosine
  /// hemisphere instead: a coarser one, from so few rays, would mostly add noise).
  static constexpr int kMaxRaysPerCell = 16, kMinRaysPerCell = 4, kMinCells = 4;

private:
  void build(int region, RayCounts& rays) const;
  const GatherKernel& k_;
  double raysPerSample_;
  int maxCells_;
  double floor_;
  uint64_t seed_;
  mutable std::vector<float> budget_;  // rays per region element (empty: no plan)
  mutable std::vector<int> region_;    // per leaf: the element its grid is measured over
  mutable std::vector<PiecewiseConstant2D> grids_;
  mutable std::unique_ptr<std::once_flag[]> once_;
  mutable std::unique_ptr<std::atomic<bool>[]> ready_;  // the fast path past call_once
};

} // namespace rg
