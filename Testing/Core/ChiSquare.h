#pragma once
// The chi-square harness of the Core tests, in the manner of pbrt-v4's chi2 test: bin the samples
// (ZPhiBins for directions in (cos theta, phi) cells, or cells of the test's own), compare with
// the expected counts (chi2Test: Pearson's statistic, bins with expected count < 5 pooled, and its
// p-value from the regularized upper incomplete gamma function), and reject below a significance
// level that is Sidak-corrected over the chi-square tests of a file (sidakLevel).
//
// Used by sampling/TestSampling.cpp. radiosity/TestCluster.cpp and gather/TestGather.cpp compare means within k
// standard errors and have no chi-square test of their own yet; a distribution test there (for
// example of the cluster or link-importance choice against its pmf) would bin with its own cells
// and call expectChi2 with the level of its file.
#include "geometry/Geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>
#include <vector>

namespace rgtest::chi2 {

/// The per-test level that keeps the family-wise level at alpha over `tests` independent tests:
/// 1 - (1 - alpha)^(1/tests).
inline double sidakLevel(double alpha, int tests) { return 1.0 - std::pow(1.0 - alpha, 1.0 / tests); }

/// Regularized upper incomplete gamma function Q(a, x) (series for x < a+1, Lentz's continued
/// fraction otherwise): the p-value of a chi-square statistic x2 on k dof is Q(k/2, x2/2).
inline double gammaQ(double a, double x) {
  if (x <= 0.0) return 1.0;
  double lpre = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1.0) {
    double ap = a, term = 1.0 / a, sum = term;
    for (int n = 0; n < 10000; ++n) {
      ap += 1.0;
      term *= x / ap;
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-16) break;
    }
    return 1.0 - sum * std::exp(lpre);
  }
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-16) break;
  }
  return std::exp(lpre) * h;
}

struct Result {
  double pValue = 0, chi2 = 0;
  int dof = 0;
  std::string error;
};

/// Pearson chi-square test of observed counts against expected counts (same total), pooling
/// bins with expected count below minExpected (pbrt-v4's scheme: sort by expected count, pool
/// the small ones, keep pooling until the pool reaches minExpected). A bin with zero expected
/// count may hold at most 1e-5 of the samples (rounding on a bin boundary), else the test fails.
inline Result chi2Test(const std::vector<double>& obs, const std::vector<double>& expd, double minExpected = 5.0) {
  Result r;
  const size_t n = obs.size();
  double total = std::accumulate(obs.begin(), obs.end(), 0.0);
  std::vector<size_t> idx(n);
  std::iota(idx.begin(), idx.end(), 0);
  std::sort(idx.begin(), idx.end(), [&](size_t a, size_t b) { return expd[a] < expd[b]; });
  double pooledObs = 0, pooledExp = 0;
  int pooled = 0;
  for (size_t i : idx) {
    if (expd[i] == 0.0) {
      if (obs[i] > total * 1e-5) {
        r.error = "bin " + std::to_string(i) + " has expected count 0 but " + std::to_string(obs[i]) + " samples";
        return r;
      }
    } else if (expd[i] < minExpected || (pooledExp > 0 && pooledExp < minExpected)) {
      pooledObs += obs[i];
      pooledExp += expd[i];
      ++pooled;
    } else {
      r.chi2 += (obs[i] - expd[i]) * (obs[i] - expd[i]) / expd[i];
      ++r.dof;
    }
  }
  if (pooled > 0) {
    r.chi2 += (pooledObs - pooledExp) * (pooledObs - pooledExp) / pooledExp;
    ++r.dof;
  }
  r.dof -= 1;
  r.pValue = r.dof > 0 ? gammaQ(0.5 * r.dof, 0.5 * r.chi2) : 1.0;
  return r;
}

/// The test passes if no bin with expected count 0 is hit, the statistic has more than minDof
/// degrees of freedom (enough bins to see a fault) and its p-value is above `level`.
inline void expectChi2(const std::vector<double>& obs, const std::vector<double>& expd, const char* what,
                       double level, int minDof = 10) {
  Result r = chi2Test(obs, expd);
  ASSERT_TRUE(r.error.empty()) << what << ": " << r.error;
  EXPECT_GT(r.dof, minDof) << what;
  EXPECT_GT(r.pValue, level) << what << ": chi2 = " << r.chi2 << " with " << r.dof << " dof, p = " << r.pValue;
}

/// nz x nphi cells of a direction's z = cos(theta) in [0, 1] and azimuth phi in [0, 2 pi), cell
/// index z-major; values on the upper edges go to the last cell.
struct ZPhiBins {
  int nz, nphi;
  int cells() const { return nz * nphi; }
  /// The azimuth of (x, y) in [0, 2 pi).
  static double azimuth(double x, double y) {
    double phi = std::atan2(y, x);
    if (phi < 0) phi += 2 * rg::kPi;
    return phi;
  }
  int cellOf(double z, double phi) const {
    int i = std::min(static_cast<int>(z * nz), nz - 1), k = std::min(static_cast<int>(phi / (2 * rg::kPi) * nphi), nphi - 1);
    return i * nphi + k;
  }
};

} // namespace rgtest::chi2
