#include "geometry/Geometry.h"
#include "geometry/SolidAngle.h"
#include <cmath>
#include <gtest/gtest.h>
#include <random>

using namespace rg;

TEST(Geometry, QuadAreaNormalCentroid) {
  Polygon q;
  q.n = 4;
  q.v = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(0, 1, 0)};
  EXPECT_DOUBLE_EQ(q.area(), 2.0);
  EXPECT_NEAR(glm::length(q.normal() - Vec3(0, 0, 1)), 0.0, 1e-15);
  EXPECT_NEAR(glm::length(q.centroid() - Vec3(1, 0.5, 0)), 0.0, 1e-15);
}

TEST(Geometry, FrameIsOrthonormalAndRightHanded) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g;
  for (int i = 0; i < 1000; ++i) {
    Vec3 n = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
    Vec3 t, b;
    makeFrame(n, t, b);
    EXPECT_NEAR(glm::dot(t, b), 0.0, 1e-12);
    EXPECT_NEAR(glm::length(t), 1.0, 1e-12);
    EXPECT_NEAR(glm::length(glm::cross(t, b) - n), 0.0, 1e-12);
  }
}

// Uniform area sampling of a non-symmetric convex quad: the sample mean converges to the
// area centroid. Tolerance: 5 standard errors of the mean per coordinate.
TEST(Geometry, UniformQuadSamplingMeanIsCentroid) {
  Polygon q;
  q.n = 4;
  q.v = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(2.5, 1, 0), Vec3(0.2, 2, 0)};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  const int N = 200000;
  Vec3 sum(0.0), sum2(0.0);
  for (int i = 0; i < N; ++i) {
    Vec3 p = q.sampleUniform(u(rng), u(rng));
    sum += p;
    sum2 += p * p;
  }
  Vec3 mean = sum / double(N);
  Vec3 var = sum2 / double(N) - mean * mean;
  Vec3 c = q.centroid();
  for (int k = 0; k < 2; ++k) EXPECT_NEAR(mean[k], c[k], 5 * std::sqrt(var[k] / N));
}

// edgeAngle (geometry/SolidAngle.h) against std::atan2, in units of the last place of atan2's
// result, over 2 million pairs: ratios s/|c| log-uniform over 1e-12..1e12 (every branch: the
// polynomial, the pi/4 shift past 1/2, the swap past 1, the c < 0 side), magnitudes over
// 1e-150..1e150, and ratios near the branch points 1/2, 1 and 2. glibc's atan2 is within 1 ulp of
// the exact angle; the largest difference seen is 2 ulp, at results just under 1/2, where an
// ulp of pi/4 (added in the shift) is two of the result. The z^2 coefficient off by 1e-13 of
// its value fails (measured: 13 ulp).
TEST(Geometry, EdgeAngleMatchesAtan2ToTwoUlp) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  auto ulps = [](double f, double r) {
    const double ulp = std::nextafter(r, HUGE_VAL) - r;
    return std::abs(f - r) / ulp;
  };
  double worst = 0;
  for (int i = 0; i < 2000000; ++i) {
    double ratio;
    const double near = 1 + (u(rng) - 0.5) * 1e-6;
    if (i % 4 == 3) ratio = 0.5 * near;  // the shift below the swap
    else if (i % 4 == 2) ratio = (i % 8 < 4 ? 1 : 2) * near;  // the swap; the shift above it
    else ratio = std::pow(10.0, 24 * u(rng) - 12);
    const double mag = std::pow(10.0, 300 * u(rng) - 150);
    const double c = (i % 16 < 8 ? 1 : -1) * mag;
    const double s = ratio * mag;
    worst = std::max(worst, ulps(edgeAngle(s, c), std::atan2(s, c)));
  }
  EXPECT_LE(worst, 2.0);
  EXPECT_EQ(edgeAngle(0.0, 1.0), 0.0);
  EXPECT_EQ(edgeAngle(0.0, -1.0), std::atan2(0.0, -1.0));
  EXPECT_EQ(edgeAngle(0.0, 0.0), 0.0);
  EXPECT_EQ(edgeAngle(1.0, 0.0), std::atan2(1.0, 0.0));
  EXPECT_EQ(edgeAngle(1.0, 1.0), std::atan2(1.0, 1.0));
  EXPECT_TRUE(std::isnan(edgeAngle(std::nan(""), 1.0)));
  EXPECT_TRUE(std::isnan(edgeAngle(1.0, std::nan(""))));
  EXPECT_TRUE(std::isnan(edgeAngle(std::nan(""), 0.0)));
}
