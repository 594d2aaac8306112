#include "sampling/PiecewiseConstant2D.h"
#include <algorithm>
#include <cmath>

namespace rg {
namespace {
constexpr double kOneMinus = 0x1.fffffffffffffp-1;  // the largest double below 1
// start[b] for b in 0..n-1: the first i with cdf[i + 1] > b / n.
void buildStart(const float* cdf, int n, uint8_t* start) {
  int i = 0;
  for (int b = 0; b < n; ++b) {
    const float u = float(b) / float(n);
    while (i < n - 1 && !(cdf[i + 1] > u)) ++i;
    start[b] = static_cast<uint8_t>(i);
  }
}
// The cell i of cdf (n + 1 entries, cdf[0] = 0, cdf[n] = 1) with cdf[i] <= u < cdf[i + 1], and
// u remapped to [0,1) within it.
int invert(const float* cdf, const uint8_t* start, int n, double& u) {
  int i = start[std::min(n - 1, static_cast<int>(u * n))];
  while (i < n - 1 && !(double(cdf[i + 1]) > u)) ++i;
  const double lo = cdf[i], w = double(cdf[i + 1]) - lo;
  u = w > 0 ? std::min((u - lo) / w, kOneMinus) : 0.5;
  return i;
}
} // namespace

PiecewiseConstant2D::PiecewiseConstant2D(int n, const std::vector<double>& w) : n_(n) {
  if (n <= 0 || n > 255) {
    n_ = 0;
    return;
  }
  double total = 0;
  for (int i = 0; i < n * n; ++i) total += w[size_t(i)];
  const bool uniform = !(total > 0) || !std::isfinite(total);
  std::vector<double> d(size_t(n) * n);
  for (int i = 0; i < n * n; ++i) d[size_t(i)] = uniform ? 1.0 : w[size_t(i)] * double(n) * n / total;
  rowCdf_.assign(size_t(n) + 1, 0.f);
  colCdf_.assign(size_t(n) * (n + 1), 0.f);
  rowStart_.resize(size_t(n));
  colStart_.resize(size_t(n) * n);
  std::vector<double> rowMass(size_t(n), 0.0), acc(size_t(n) + 1);
  double all = 0;
  for (int r = 0; r < n; ++r) {
    acc[0] = 0;
    for (int c = 0; c < n; ++c) acc[c + 1] = acc[c] + d[size_t(r) * n + c];
    rowMass[size_t(r)] = acc[n];
    all += acc[n];
    float* cdf = &colCdf_[size_t(r) * (n + 1)];
    for (int c = 1; c < n; ++c) cdf[c] = acc[n] > 0 ? float(acc[c] / acc[n]) : float(c) / n;
    cdf[n] = 1.f;
    buildStart(cdf, n, &colStart_[size_t(r) * n]);
  }
  double run = 0;
  for (int r = 1; r < n; ++r) {
    run += rowMass[size_t(r - 1)];
    rowCdf_[r] = float(run / all);
  }
  rowCdf_[n] = 1.f;
  buildStart(rowCdf_.data(), n, rowStart_.data());
}

double PiecewiseConstant2D::sample(double& u0, double& u1) const {
  if (n_ == 0) return 1.0;
  const int r = invert(rowCdf_.data(), rowStart_.data(), n_, u0);
  const int c = invert(&colCdf_[size_t(r) * (n_ + 1)], &colStart_[size_t(r) * n_], n_, u1);
  u0 = (r + u0) / n_;
  u1 = (c + u1) / n_;
  return cellDensity(r, c);
}

double PiecewiseConstant2D::cellDensity(int r, int c) const {
  // From the very cdfs the sampling inverts, so the density is the sampling's to the last bit.
  const float* cdf = &colCdf_[size_t(r) * (n_ + 1)];
  return double(n_) * n_ * (double(rowCdf_[r + 1]) - double(rowCdf_[r])) * (double(cdf[c + 1]) - double(cdf[c]));
}

double PiecewiseConstant2D::density(double u0, double u1) const {
  if (n_ == 0) return 1.0;
  const int r = std::clamp(static_cast<int>(u0 * n_), 0, n_ - 1);
  const int c = std::clamp(static_cast<int>(u1 * n_), 0, n_ - 1);
  return cellDensity(r, c);
}

} // namespace rg
