// Clustering (radiosity/Cluster.h): the hierarchy, the cluster links' estimates, and clustered
// solutions against all-pairs ones.
#include "Error.h"
#include "gather/Gather.h"
#include "io/SolutionFile.h"
#include "radiosity/Cluster.h"
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <cmath>
#include <random>

using namespace rg;
using namespace rgtest;

namespace {
using Clustering = RadiosityOptions::Clustering;

// Without contact imprinting: these tests compare the clustered solver with all pairs on one
// fixed mesh. (At 50 mm the clustered solve's reflected power is -0.27% of all pairs' uncut and
// -1.12% cut: the cut raises all pairs' by 0.86% (the floor beside the blocks no longer dimmed)
// and leaves the clustered one where it was. Clustering over cut faces: issue 11.)
PatchMesh cornell(double patchSize) {
  MeshOptions mo;
  mo.maxEdge = patchSize;
  mo.contactGap = 0;
  return meshScene(loadScene(std::string(RG_DATA_DIR) + "/cornell_box.obj"), mo);
}

// A closed unit box (reflectance 0.7) with a 0.2 x 0.2 lamp 0.001 below the ceiling: the
// ceiling tiles behind the lamp are hidden from everything.
PatchMesh lampBox(double patchSize) {
  Scene s;
  const int w = addMaterial(s, RGB(0.7), RGB(0.0)), lamp = addMaterial(s, RGB(0.0), RGB(50.0));
  const int mats[6] = {w, w, w, w, w, w};
  s = closedBox(1.0, Vec3(0.0), mats, s);
  const Vec3 below(0.5, 0.0, 0.5);
  addQuad(s, Vec3(0.4, 0.999, 0.4), Vec3(0.6, 0.999, 0.4), Vec3(0.6, 0.999, 0.6), Vec3(0.4, 0.999, 0.6), lamp, &below);
  MeshOptions mo;
  mo.maxEdge = patchSize;
  mo.contactGap = 0;  // the tiles behind the lamp stay whole (their exposure is the test)
  return meshScene(s, mo);
}

std::unique_ptr<RadiositySolver> solved(const PatchMesh& mesh, Clustering c, double eps = 2e-4, int maxIterations = 200,
                                        int threads = 0, double partialRefine = RadiosityOptions{}.partialRefine) {
  RadiosityOptions o;
  o.partialRefine = partialRefine;
  o.eps = eps;
  o.clustering = c;
  o.maxIterations = maxIterations;
  o.threads = threads;
  auto s = std::make_unique<RadiositySolver>(mesh, o);
  s->solve();
  return s;
}

double reflectedPower(const std::unique_ptr<RadiositySolver>& s) {
  return s->stats().totalPower - s->stats().emittedPower;
}
}  // namespace

// Every patch sits in exactly one leaf slot; a cluster's range, area and box are its patches'.
TEST(ClusterTree, PartitionsThePatches) {
  const PatchMesh mesh = cornell(100);
  const ClusterTree t(mesh);
  const int n = static_cast<int>(mesh.patches.size());
  ASSERT_EQ(t.size(), n - 1);
  std::vector<int> seen(size_t(n), 0);
  for (int c = 0; c < t.size(); ++c) {
    const ClusterNode& nd = t.node(c);
    double area = 0;
    for (int i = nd.first; i < nd.first + nd.count; ++i) {
      const Patch& p = mesh.patches[size_t(t.order()[size_t(i)])];
      area += p.area;
      for (int k = 0; k < p.poly.n; ++k)
        for (int a = 0; a < 3; ++a) {
          EXPECT_GE(p.poly.v[size_t(k)][a], nd.box.lo[a]);
          EXPECT_LE(p.poly.v[size_t(k)][a], nd.box.hi[a]);
        }
      EXPECT_TRUE(t.contains(c, t.order()[size_t(i)]));
    }
    EXPECT_NEAR(nd.area, area, 1e-9 * area);
    int counted = 0;
    for (int k : nd.child) {
      if (k >= 0) {
        EXPECT_EQ(t.node(k).parent, c);
        counted += t.node(k).count;
      } else {
        seen[size_t(-1 - k)]++;
        EXPECT_EQ(t.parentOfPatch(-1 - k), c);
        counted += 1;
      }
    }
    EXPECT_EQ(counted, nd.count);
  }
  for (int p = 0; p < n; ++p) EXPECT_EQ(seen[size_t(p)], 1) << "patch " << p;
}

// samplePatch maps [0,1) onto the cluster's patches in proportion to area: on a grid of M
// points each patch gets its area share of them to within 2 points.
TEST(ClusterTree, SamplesInProportionToArea) {
  const PatchMesh mesh = cornell(100);
  const ClusterTree t(mesh);
  for (int c : {0, t.node(0).child[0] >= 0 ? t.node(0).child[0] : 0}) {
    const ClusterNode& nd = t.node(c);
    const int M = 200000;
    std::vector<int> hits(mesh.patches.size(), 0);
    for (int m = 0; m < M; ++m) {
      double u = (m + 0.5) / M;
      const int p = t.samplePatch(c, u);
      ASSERT_TRUE(t.contains(c, p));
      ASSERT_GE(u, 0.0);
      ASSERT_LT(u, 1.0);
      hits[size_t(p)]++;
    }
    for (int i = nd.first; i < nd.first + nd.count; ++i) {
      const int p = t.order()[size_t(i)];
      EXPECT_NEAR(hits[size_t(p)], M * mesh.patches[size_t(p)].area / nd.area, 2.0) << "patch " << p;
    }
  }
}

// The projected area from the axis sums: exact when every normal is axis-aligned (a box),
// an upper bound otherwise (the Cornell box's rotated blocks).
TEST(ClusterTree, ProjectedAreaFromAxisSums) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (const bool axisAligned : {true, false}) {
    MeshOptions mo;
    mo.maxEdge = 0.25;
    const PatchMesh mesh = axisAligned ? meshScene(uniformBox(0.5, 1.0), mo) : cornell(100);
    const ClusterTree t(mesh);
    for (int trial = 0; trial < 50; ++trial) {
      const Vec3 w = glm::normalize(Vec3(g(rng), g(rng), g(rng)));
      const int c = trial % t.size();
      const ClusterNode& nd = t.node(c);
      double exact = 0;
      for (int i = nd.first; i < nd.first + nd.count; ++i) {
        const Patch& p = mesh.patches[size_t(t.order()[size_t(i)])];
        exact += p.area * std::max(0.0, glm::dot(p.normal, w));
      }
      if (axisAligned) EXPECT_NEAR(t.projectedArea(c, w), exact, 1e-9 * nd.area);
      else EXPECT_GE(t.projectedArea(c, w), exact - 1e-9 * nd.area);
    }
  }
}

// The sampled form factors of cluster links are unbiased: in a closed box the closure of every
// patch (sum of F vis over its links, plus its share of its cluster ancestors' links) is 1, so
// its mean over 600 patches must be within 4 standard errors of 1 (the link streams are
// independent). A form factor off by 2% (e.g. the cluster's area or the 1/pi wrong) fails by far
// more, and so does a spread to the receiver cluster's patches that loses or doubles light.
TEST(Clustering, ClosureInAClosedBoxIsOne) {
  MeshOptions mo;
  mo.maxEdge = 0.1;
  const PatchMesh mesh = meshScene(uniformBox(0.5, 1.0), mo);
  const auto s = solved(mesh, Clustering::On, 1e30);
  ASSERT_GT(s->solution().clusterLinks(), size_t(mesh.patches.size()));
  ASSERT_GT(s->solution().clusterReceiverLinks(), size_t(0));
  const int n = s->stats().patches;
  const std::vector<double> fromClusters = s->solution().clusterReceiverTransport();
  double sum = 0, sum2 = 0;
  for (int p = 0; p < n; ++p) {
    auto [b, e] = s->linksOf(p);
    double c = fromClusters[size_t(p)];
    for (auto* l = b; l != e; ++l) c += l->transport();
    sum += c;
    sum2 += c * c;
  }
  const double mean = sum / n, sd = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  EXPECT_GT(sd, 0.0);  // sampled, not exact: the test measures something
  EXPECT_NEAR(mean, 1.0, 4 * sd / std::sqrt(double(n)));
  // All links are far fewer than the n(n-1) all-pairs links.
  EXPECT_LT(s->stats().links, n * (n - 1) / 4);
}

// A lamp just below the ceiling hides the tiles behind it. Were their area counted in the
// cluster's mean radiance, the lamp's light would be diluted: without the exposure weights the
// first bounce (no refinement, one sweep) comes out 8.2% low here (run with the solver's
// exposure left at 1). With them it must be within 3% of all pairs: measured +1.7%, the spread
// of the lamp's light over the receiver clusters at this coarsest level, which refinement
// removes. The exposure of the tiles behind the lamp must be under 0.1, the lamp's over 0.95.
TEST(Clustering, HiddenAreaDoesNotDiluteALamp) {
  const PatchMesh mesh = lampBox(0.1);
  const auto all = solved(mesh, Clustering::Off, 1e30, 1);
  const auto clu = solved(mesh, Clustering::On, 1e30, 1);
  ASSERT_GT(clu->solution().clusterLinks(), size_t(0));
  std::printf("first bounce, clustered / all pairs: %.4f\n", reflectedPower(clu) / reflectedPower(all));
  EXPECT_NEAR(reflectedPower(clu) / reflectedPower(all), 1.0, 0.03);
  const RadiositySolution& sol = clu->solution();
  for (int p = 0; p < sol.patches(); ++p) {
    const Element& e = sol.elements()[size_t(p)];
    const Vec3 c = e.poly.centroid();
    const bool behindLamp = e.normal.y < -0.5 && c.y > 0.9995 && std::abs(c.x - 0.5) < 0.1 && std::abs(c.z - 0.5) < 0.1;
    if (behindLamp) EXPECT_LT(sol.exposure(p), 0.1) << "tile " << p;  // measured <= 0.079 (grazing rays through the 1 mm gap)
    if (e.Le.maxc() > 0) EXPECT_GT(sol.exposure(p), 0.95) << "lamp " << p;
  }
}

// Against all pairs on the Cornell box (1,281 patches) at the default eps: the clustered
// solution's reflected power within 0.6% (measured -0.30%; the unclustered solution's own
// discretisation error is larger: its total power moves 0.4% from 100 to 50 mm patches), and
// within 0.4% at eps 2e-5 (measured -0.05%; +0.03% with --cluster-oracle max). With --partial-refine 1 the first fails (-1.2%, with
// 84 k links instead of 124 k): the knob must buy accuracy with links.
TEST(Clustering, AgreesWithAllPairsOnTheCornellBox) {
  const PatchMesh mesh = cornell(50);
  const auto all = solved(mesh, Clustering::Off);
  const auto clu = solved(mesh, Clustering::On);
  const auto fine = solved(mesh, Clustering::On, 2e-5);
  const auto loose = solved(mesh, Clustering::On, 2e-4, 200, 0, 1.0);
  const double e1 = reflectedPower(clu) / reflectedPower(all) - 1, e2 = reflectedPower(fine) / reflectedPower(all) - 1;
  std::printf("clustered reflected power vs all pairs: eps 2e-4 %+.3f%%, 2e-5 %+.3f%%; links %d vs %d\n", 100 * e1,
              100 * e2, clu->stats().links, all->stats().links);
  EXPECT_LT(std::abs(e1), 0.006);
  EXPECT_LT(std::abs(e2), 0.004);
  EXPECT_LT(clu->stats().links, all->stats().links / 3);
  const double e0 = reflectedPower(loose) / reflectedPower(all) - 1;
  std::printf("--partial-refine 1: %+.3f%%, %d links\n", 100 * e0, loose->stats().links);
  EXPECT_LT(loose->stats().links, clu->stats().links);
  EXPECT_GT(std::abs(e0), 2 * std::abs(e1));
}

// Linking grows as about n log n, not n^2: 3.8 times the patches (50 -> 25 mm on the Cornell
// box) must give links growing with an exponent below 1.5 (all pairs: 2; measured 1.05).
TEST(Clustering, LinksGrowSubquadratically) {
  const PatchMesh m1 = cornell(50), m2 = cornell(25);
  const auto a = solved(m1, Clustering::On, 1e30, 1), b = solved(m2, Clustering::On, 1e30, 1);
  const double patches = double(m2.patches.size()) / double(m1.patches.size());
  const double links = double(b->stats().links) / double(a->stats().links);
  std::printf("patches x%.2f -> links x%.2f (exponent %.2f)\n", patches, links, std::log(links) / std::log(patches));
  EXPECT_GT(patches, 3.5);
  EXPECT_LT(std::log(links) / std::log(patches), 1.5);
}

TEST(Clustering, DeterministicAcrossThreadCounts) {
  const PatchMesh mesh = cornell(100);
  const auto a = solved(mesh, Clustering::On, 2e-4, 200, 1), b = solved(mesh, Clustering::On, 2e-4, 200, 2);
  ASSERT_EQ(a->elements().size(), b->elements().size());
  ASSERT_EQ(a->links().size(), b->links().size());
  for (size_t i = 0; i < a->elements().size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a->elements()[i].L[c], b->elements()[i].L[c]) << "element " << i;
}

// A clustered solution written and read back rebuilds the same tree from its mesh: every
// cluster link's radiance, as the solver gathers it, is bit for bit the same.
TEST(Clustering, SolutionFileRoundTrip) {
  const PatchMesh mesh = cornell(100);
  const auto s = solved(mesh, Clustering::On);
  ScopedTempDir dir;
  const std::string path = dir.path() + "/sol.vtm";
  writeSolution(path, s->solution());
  const LoadedSolution back = readSolution(path);
  const RadiositySolution& r = *back.solution;
  ASSERT_EQ(r.clusterLinks(), s->solution().clusterLinks());
  ASSERT_EQ(r.links().size(), s->links().size());
  size_t checked = 0;
  for (size_t i = 0; i < r.links().size(); ++i) {
    const Link& l = r.links()[i];
    ASSERT_EQ(l.source, s->links()[i].source);
    if (!l.fromCluster()) continue;
    // Seen from the receiver: an element's centroid along its normal, or, for a cluster
    // receiver (no element: its index is a cluster reference), its box's centre along +z.
    Vec3 x, n;
    if (l.toCluster()) {
      const Bounds& box = r.clusters().node(clusterOfRef(l.receiver)).box;
      x = 0.5 * (box.lo + box.hi);
      n = Vec3(0, 0, 1);
    } else {
      const Element& e = r.elements()[size_t(l.receiver)];
      x = e.poly.centroid();
      n = e.normal;
    }
    const RGB a = r.clusterRadianceSeen(clusterOfRef(l.source), x, n);
    const RGB b = s->solution().clusterRadianceSeen(clusterOfRef(l.source), x, n);
    for (int c = 0; c < 3; ++c) ASSERT_EQ(a[c], b[c]);
    ++checked;
  }
  EXPECT_EQ(checked, r.clusterLinks());
}

// Every estimator renders a clustered solution (the agreement in expectation is the
// GatherImages.EveryEstimatorAgreesOnAClustered* tests); formfactors, not there, at least gives
// the image mean of nee within 5 standard errors of the two (its cluster terms are one
// area x radiance sample each).
TEST(Clustering, FormFactorsRendersAClusteredSolution) {
  const PatchMesh mesh = cornell(100);
  const auto s = solved(mesh, Clustering::On);
  ASSERT_GT(s->solution().clusterLinks(), size_t(0));
  const Camera cam = *loadScene(std::string(RG_DATA_DIR) + "/cornell_box.obj").camera;
  auto mean = [&](const char* e, double& se) {
    GatherOptions o;
    o.estimator = e;
    o.camera = cam;
    o.width = o.height = 32;
    o.spp = 16;
    o.threads = 2;
    Gatherer g(s->solution(), o);
    const Image img = g.render();
    // The image mean over pixels and channels. A pixel's three channels come from the same
    // paths, so the standard error of their average is bounded by their average standard
    // error (fully correlated), not sqrt(sum)/3 (independent); pixels are independent.
    double m = 0, v = 0;
    const size_t n = img.rgb.size(), px = n / 3;
    for (size_t i = 0; i < n; ++i) {
      EXPECT_TRUE(std::isfinite(img.rgb[i]));
      m += img.rgb[i] / n;
    }
    for (size_t i = 0; i < px; ++i) {
      const double sp = (double(img.stdErr[3 * i]) + img.stdErr[3 * i + 1] + img.stdErr[3 * i + 2]) / 3;
      v += sp * sp / (double(px) * px);
    }
    se = std::sqrt(v);
    return m;
  };
  double se1, se2;
  const double a = mean("formfactors", se1), b = mean("nee", se2);
  EXPECT_NEAR(a, b, 5 * std::hypot(se1, se2));
}

// The deviation oracle (RadiosityOptions::clusterOracle) refines a partly visible cluster link
// further only as far as its source's radiance strays from the cluster's mean. Its inputs, per
// cluster: the mean of the patches' radiance and their mean absolute deviation from it, both by
// area * exposure, against the definition evaluated here from each cluster's patch range, on a
// restored solution whose patch radiances are set by hand (two values, alternating; exposures
// varied), and 0 for uniform radiance.
TEST(Clustering, RadianceDeviationIsTheWeightedMeanAbsoluteDeviation) {
  const PatchMesh mesh = lampBox(0.1);
  const auto solver = solved(mesh, Clustering::On, 1e30, 1);
  const RadiositySolution& base = solver->solution();
  ASSERT_GT(base.clusterLinks(), size_t(0));
  const int P = base.patches();
  for (bool uniform : {false, true}) {
    std::vector<Element> el = base.elements();
    std::vector<double> exposure(static_cast<size_t>(P));
    for (int p = 0; p < P; ++p) {
      el[size_t(p)].L = RGB(uniform || p % 2 ? 1.0 : 3.0, 0.5, 0.25);
      exposure[size_t(p)] = 0.25 + 0.5 * double(p % 3) / 2;
    }
    const RadiositySolution s = RadiositySolution::restore(mesh, el, base.links(), exposure);
    const auto& order = s.clusters().order();
    double worstMean = 0, worstDev = 0, largest = 0;
    for (int c = 0; c < s.clusters().size(); ++c) {
      const ClusterNode& nd = s.clusters().node(c);
      double A = 0, AL = 0;
      for (int i = nd.first; i < nd.first + nd.count; ++i) {
        const int p = order[size_t(i)];
        A += el[size_t(p)].area * exposure[size_t(p)];
        AL += el[size_t(p)].area * exposure[size_t(p)] * el[size_t(p)].L.r;
      }
      const double mean = AL / A;
      double dev = 0;
      for (int i = nd.first; i < nd.first + nd.count; ++i) {
        const int p = order[size_t(i)];
        dev += el[size_t(p)].area * exposure[size_t(p)] * std::abs(el[size_t(p)].L.r - mean);
      }
      dev /= A;
      worstMean = std::max(worstMean, std::abs(s.clusterMeanRadiance(c) - mean));
      worstDev = std::max(worstDev, std::abs(s.clusterRadianceDeviation(c) - dev));
      largest = std::max(largest, s.clusterRadianceDeviation(c));
    }
    EXPECT_LT(worstMean, 1e-12);
    EXPECT_LT(worstDev, 1e-12);
    if (uniform) EXPECT_LT(largest, 1e-12);
    else EXPECT_GT(largest, 0.5);  // (two values 2 apart: up to 1 at an even split)
  }
}
