// Shaft culling (radiosity/Shaft.h): the hierarchy over the patches answers exactly as testing
// every patch on its own would, and the answers are right where they are known.
#include "radiosity/Shaft.h"
#include <gtest/gtest.h>
#include <cmath>
#include <random>
#include <vector>

using namespace rg;

namespace {

Polygon square(const Vec3& c, const Vec3& u, const Vec3& v) {
  Polygon p;
  p.n = 4;
  p.v = {c - u - v, c + u - v, c + u + v, c - u + v};
  return p;
}

// The per-patch answer: patch q alone in a tester of its own.
bool clearOneByOne(const std::vector<Polygon>& patches, const Polygon& a, int pa, const Polygon& b, int pb) {
  for (size_t q = 0; q < patches.size(); ++q) {
    if (int(q) == pa || int(q) == pb) continue;
    if (!ShaftTester({patches[q]}).clear(a, -1, b, -1)) return false;
  }
  return true;
}

}  // namespace

TEST(Shaft, KnownAnswersBetweenTwoFacingSquares) {
  const Polygon a = square(Vec3(0, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));
  const Polygon b = square(Vec3(0, 0, 1), Vec3(0.5, 0, 0), Vec3(0, -0.5, 0));
  const Polygon mid = square(Vec3(0, 0, 0.5), Vec3(0.05, 0, 0), Vec3(0, 0.05, 0));
  const Polygon aside = square(Vec3(3, 0, 0.5), Vec3(0.05, 0, 0), Vec3(0, 0.05, 0));
  const Polygon beside = square(Vec3(2, 0, 0), Vec3(0.5, 0, 0), Vec3(0, 0.5, 0));  // a's plane, outside
  EXPECT_FALSE(ShaftTester({a, b, mid}).clear(a, 0, b, 1));
  EXPECT_TRUE(ShaftTester({a, b, aside}).clear(a, 0, b, 1));
  EXPECT_TRUE(ShaftTester({a, b, beside}).clear(a, 0, b, 1));
  // The blocker among many patches far away: the hierarchy still finds it.
  std::vector<Polygon> many{a, b};
  for (int i = 0; i < 500; ++i)
    many.push_back(square(Vec3(5 + 0.1 * (i % 20), 0.1 * (i / 20), 0.5), Vec3(0.03, 0, 0), Vec3(0, 0.03, 0)));
  EXPECT_TRUE(ShaftTester(many).clear(a, 0, b, 1));
  many.insert(many.begin() + 250, mid);
  EXPECT_FALSE(ShaftTester(many).clear(a, 0, b, 1));
}

// Random small squares in a unit cube, random pairs among them: the tester over all of them gives
// each pair the answer of the patches tested one by one. Both answers occur often (170 clear,
// 130 blocked), so a pruning
// that skips a blocker (or keeps one it should not) shows.
TEST(Shaft, HierarchyAnswersAsEveryPatchTestedAlone) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  auto unit = [&] {
    for (;;) {
      Vec3 w(2 * U(rng) - 1, 2 * U(rng) - 1, 2 * U(rng) - 1);
      const double l = glm::length(w);
      if (l > 0.1 && l <= 1) return w / l;
    }
  };
  std::vector<Polygon> patches;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 n = unit();
    Vec3 u = glm::normalize(glm::cross(n, unit())), v = glm::cross(n, u);
    const double s = 0.003 + 0.012 * U(rng);
    patches.push_back(square(Vec3(U(rng), U(rng), U(rng)), s * u, s * v));
  }
  const ShaftTester all(patches);
  int clear = 0, blocked = 0;
  for (int k = 0; k < 300; ++k) {
    const int pa = int(U(rng) * patches.size()), pb = int(U(rng) * patches.size());
    if (pa == pb) continue;
    const bool want = clearOneByOne(patches, patches[size_t(pa)], pa, patches[size_t(pb)], pb);
    ASSERT_EQ(all.clear(patches[size_t(pa)], pa, patches[size_t(pb)], pb), want) << "pair " << pa << ", " << pb;
    (want ? clear : blocked)++;
  }
  EXPECT_GT(clear, 30);
  EXPECT_GT(blocked, 30);
}
