// Tests of sampling/PiecewiseConstant2D: the density it reports is the one it samples (a
// chi-square test at significance 1e-3, Sidak-corrected over this file's 2 tests, with cells whose
// expected counts are exact), it integrates to 1, and importance sampling a function shaped like
// the weights has zero variance (to float rounding).
#include "sampling/PiecewiseConstant2D.h"
#include "sampling/Random.h"
#include "ChiSquare.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

using namespace rg;
namespace chi2 = rgtest::chi2;

namespace {
constexpr int kNumChi2Tests = 2;
const double kLevel = chi2::sidakLevel(1e-3, kNumChi2Tests);

// n x n weights with a dynamic range of 1e3, some cells zero (a row and a column entirely).
std::vector<double> weights(int n, Rng& rng) {
  std::vector<double> w(size_t(n) * n);
  for (int r = 0; r < n; ++r)
    for (int c = 0; c < n; ++c) {
      const double v = std::pow(10.0, 3 * rng.uniform());
      w[size_t(r) * n + c] = (r == 2 || c == n - 1 || (r + c) % 5 == 0) ? 0.0 : v;
    }
  return w;
}

// Samples binned in 2 x 2 sub-cells per cell (the density is uniform within a cell, so each
// sub-cell expects a quarter of the cell's share): the remap within the cell is tested too.
void chi2OfSamples(int n, const std::vector<double>& w, uint64_t seed, const char* what) {
  const PiecewiseConstant2D g(n, w);
  double total = 0;
  for (double v : w) total += v;
  const int m = 2 * n, N = 400000;
  std::vector<double> obs(size_t(m) * m, 0.0), expd(size_t(m) * m, 0.0);
  for (int r = 0; r < m; ++r)
    for (int c = 0; c < m; ++c) expd[size_t(r) * m + c] = N * w[size_t(r / 2) * n + c / 2] / total / 4;
  Rng rng(seed);
  double maxRel = 0;
  for (int i = 0; i < N; ++i) {
    double u0 = rng.uniform(), u1 = rng.uniform();
    const double d = g.sample(u0, u1);
    ASSERT_GE(u0, 0.0);
    ASSERT_LT(u0, 1.0);
    ASSERT_GE(u1, 0.0);
    ASSERT_LT(u1, 1.0);
    const int r = std::min(m - 1, int(u0 * m)), c = std::min(m - 1, int(u1 * m));
    obs[size_t(r) * m + c] += 1;
    // The density returned is the cell's weight over the mean weight, up to the float cdfs'
    // rounding: each entry within 2^-24, so a cell of probability p (here at least about 4e-6:
    // weights in [1, 1e3] over up to 256 cells) is within 4 * 2^-24 / p = 6e-5 of its share.
    // (The density returned is computed from those same cdfs: it is exactly the sampled one.)
    const double want = w[size_t(r / 2) * n + c / 2] * n * n / total;
    maxRel = std::max(maxRel, std::fabs(d - want) / want);
    EXPECT_EQ(d, g.density(u0, u1));
  }
  EXPECT_LT(maxRel, 1e-4) << what;
  chi2::expectChi2(obs, expd, what, kLevel);
}
} // namespace

TEST(PiecewiseConstant2D, SamplesItsWeightsChi2) {
  Rng rng(3);
  chi2OfSamples(8, weights(8, rng), 11, "8 x 8 weights");
  chi2OfSamples(16, weights(16, rng), 12, "16 x 16 weights");
}

TEST(PiecewiseConstant2D, IntegratesToOneAndFlattensItsOwnShape) {
  Rng rng(5);
  const int n = 16;
  const std::vector<double> w = weights(n, rng);
  const PiecewiseConstant2D g(n, w);
  // The density's integral: midpoints of a grid fine enough to hold every cell whole.
  double integral = 0;
  const int k = 8 * n;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) integral += g.density((i + 0.5) / k, (j + 0.5) / k);
  EXPECT_NEAR(integral / (double(k) * k), 1.0, 1e-6);
  // f shaped like the weights: f / density is the same constant (its integral) at every sample,
  // to the float cdfs' rounding (above: 1e-4).
  double total = 0;
  for (double v : w) total += v;
  const double want = total / (double(n) * n);
  for (int i = 0; i < 10000; ++i) {
    double u0 = rng.uniform(), u1 = rng.uniform();
    const double d = g.sample(u0, u1);
    const double f = w[size_t(std::min(n - 1, int(u0 * n))) * n + std::min(n - 1, int(u1 * n))];
    ASSERT_GT(f, 0.0) << "a zero-weight cell was sampled";
    ASSERT_NEAR(f / d, want, 1e-4 * want);
  }
}

TEST(PiecewiseConstant2D, AllZeroOrNoCellsIsUniform) {
  for (const auto& g : {PiecewiseConstant2D(), PiecewiseConstant2D(4, std::vector<double>(16, 0.0)),
                        PiecewiseConstant2D(256, std::vector<double>(256 * 256, 1.0))}) {
    double u0 = 0.3, u1 = 0.7;
    const double d = g.sample(u0, u1);
    EXPECT_DOUBLE_EQ(d, 1.0);
    EXPECT_NEAR(u0, 0.3, 1e-12);
    EXPECT_NEAR(u1, 0.7, 1e-12);
    EXPECT_DOUBLE_EQ(g.density(0.9, 0.1), 1.0);
  }
}
