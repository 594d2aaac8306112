#pragma once
// A piecewise-constant density on the unit square over an n x n grid of cells, sampled by
// inversion (the row by its marginal, then the column within the row), so that a stratified
// set of pairs stays stratified within each row's share. Used by the guided hemisphere of nee
// (gather/HemisphereGuide.h), whose grid lives on the square that the concentric map sends to
// the cosine-weighted hemisphere.
#include <cstdint>
#include <vector>

namespace rg {

class PiecewiseConstant2D {
public:
  PiecewiseConstant2D() = default;
  /// n x n cell weights (n <= 255), row-major (w[r * n + c] for u0 in [r/n, (r+1)/n), u1 in [c/n, (c+1)/n)),
  /// each >= 0 and finite. All zero (or n = 0): the uniform density.
  PiecewiseConstant2D(int n, const std::vector<double>& w);
  int cells() const { return n_; }
  /// Maps (u0, u1) in [0,1)^2 to a point of the square distributed with this density, in place;
  /// returns the density there (relative to the uniform one, so its mean over the square is 1).
  double sample(double& u0, double& u1) const;
  /// The density at (u0, u1).
  double density(double u0, double u1) const;

private:
  double cellDensity(int r, int c) const;
  int n_ = 0;
  // Floats: the grids of many receivers are read at random by every sample.
  std::vector<float> rowCdf_;   // n + 1
  std::vector<float> colCdf_;   // n rows of n + 1
  // Per cdf, for each of n equal bins of u, the first cell whose upper end exceeds the bin's
  // start: the search starts there (a step or two, not a bisection).
  std::vector<uint8_t> rowStart_, colStart_;
};

} // namespace rg
