#include "geometry/Geometry.h"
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
