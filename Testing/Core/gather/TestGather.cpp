// Tests of the final gather: every estimator is an unbiased estimator of the same integral
// I(x) = integral L~ G dA over the radiosity solution; furnace exactness; determinism.
#include "Error.h"
#include "gather/Gather.h"
#include "scene/Meshing.h"
#include "radiosity/Radiosity.h"
#include "radiosity/Solution.h"
#include "sampling/Sampling.h"
#include "gather/Estimator.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

using namespace rg;
using namespace rgtest;

namespace {
struct Estimate { RGB mean, se; };

// M independent samples of I(x) with the gatherer's estimator; mean and standard error.
Estimate sampleMany(const Gatherer& g, const Vec3& x, int leaf, int M, uint64_t seed) {
  Rng rng(seed, 17);
  RGB sum(0.0), sum2(0.0);
  RayCounts rays;
  const GatherPoint p{x, g.kernel().elements()[leaf].normal, leaf};
  for (int i = 0; i < M; ++i) {
    SampleContext c(rng, rays);
    c.u[0] = rng.uniform();
    c.u[1] = rng.uniform();
    RGB v = g.irradiance(p, c);
    sum += v;
    sum2 += v * v;
  }
  Estimate e;
  e.mean = sum * (1.0 / M);
  for (int c = 0; c < 3; ++c) e.se[c] = std::sqrt(std::max(0.0, sum2[c] / M - e.mean[c] * e.mean[c]) / M);
  return e;
}

// A closed box (unit cube) with a coloured light in the ceiling and a floating blocker, so that
// the floor has shadows and partly visible links.
Scene occludedScene() {
  Scene sc;
  int white = addMaterial(sc, RGB(0.7), RGB(0.0), "white");
  int red = addMaterial(sc, RGB(0.7, 0.2, 0.1), RGB(0.0), "red");
  int light = addMaterial(sc, RGB(0.5), RGB(20.0, 12.0, 5.0), "light");
  const int mats[6] = {red, white, white, white, white, white};
  sc = closedBox(1.0, Vec3(0.0), mats, sc);
  const Vec3 below(0.5, 0.0, 0.5), above(0.5, 1.0, 0.5);
  addQuad(sc, Vec3(0.4, 0.999, 0.4), Vec3(0.6, 0.999, 0.4), Vec3(0.6, 0.999, 0.6), Vec3(0.4, 0.999, 0.6), light, &below);
  // Blocker: a horizontal square facing down and one facing up, 1e-3 apart (coincident
  // back-to-back faces would make the closest hit ambiguous).
  addQuad(sc, Vec3(0.3, 0.5, 0.3), Vec3(0.7, 0.5, 0.3), Vec3(0.7, 0.5, 0.7), Vec3(0.3, 0.5, 0.7), white, &below);
  addQuad(sc, Vec3(0.3, 0.501, 0.3), Vec3(0.7, 0.501, 0.3), Vec3(0.7, 0.501, 0.7), Vec3(0.3, 0.501, 0.7), white, &above);
  return sc;
}

// Patch-level links only (no refinement), iterated to a relative change of 1e-14: in a closed
// furnace box this radiosity solution is exact (see the radiosity furnace tests).
RadiosityOptions patchLevelFurnaceOptions() {
  RadiosityOptions ro;
  ro.eps = 1e30;
  ro.tolerance = 1e-14;
  ro.maxIterations = 1000;
  return ro;
}

GatherOptions opts(const std::string& e, Method m = Method::B, ColourMode c = ColourMode::Balance) {
  GatherOptions o;
  o.estimator = e;
  o.method = m;
  o.colour = c;
  // Every estimator here integrates the same L~: nee reads the leaf's average, as the others
  // do (its linear read, the default, integrates a slightly different L~: TestLinearRead.cpp).
  o.read = GatherOptions::Read::Flat;
  o.camera.eye = Vec3(0.5, 0.5, 0.05);
  o.camera.target = Vec3(0.5, 0.5, 1.0);
  o.camera.up = Vec3(0, 1, 0);
  o.camera.fovyDeg = 60;
  return o;
}
} // namespace

// All estimators 2.1-2.4 (2.4 with each of A-D, both colour modes) agree in expectation at
// points on the floor in and out of the blocker's shadow. Reference: the per-pixel form factor
// estimator 2.3 with many samples. Each comparison allows 5 combined standard errors
// (false-failure probability ~6e-7 each, so ~2e-5 over the ~30 comparisons).
TEST(Gather, EstimatorsAgreeOnAnOccludedScene) {
  PatchMesh mesh = meshScene(occludedScene());
  RadiosityOptions ro;
  ro.eps = 1e-3;
  RadiositySolver s(mesh, ro);
  s.solve();
  ASSERT_GT(s.stats().linksPartial, 0);
  const int floor = 2;  // y = 0 face
  const Vec3 points[3] = {Vec3(0.5, 0.0, 0.5), Vec3(0.25, 0.0, 0.6), Vec3(0.1, 0.0, 0.1)};
  // nee and mis also with their emitters by solid angle only (lightAreaBeyond 0; default 2).
  // nee's hemisphere is guided by default (GatherOptions::guide; here, with no image to plan
  // for, every leaf has a full grid); guide 0 is the cosine hemisphere.
  struct Cfg {
    std::string e; Method m; ColourMode c; int M, candidates = 0, control = 0; double areaBeyond = 2;
    double guide = GatherOptions().guide;
  };
  const Cfg cfgs[] = {
      {"nee", Method::B, ColourMode::Sum, 100000, 0, 0, 2, 0.0},
      {"nee", Method::B, ColourMode::Sum, 100000, 0, 16, 2, 0.0},
      {"nee", Method::B, ColourMode::Sum, 100000, 0, 16},
      {"nee", Method::B, ColourMode::Sum, 100000, 0, 0, 0.0},
      {"mis", Method::B, ColourMode::Balance, 100000, 0, 0, 0.0},
      {"mis", Method::B, ColourMode::Balance, 100000},  // its links by area beyond 2 radii too
      {"links", Method::B, ColourMode::Balance, 100000, 8},
      {"links", Method::D, ColourMode::Sum, 100000, 8},
      {"hemisphere", Method::B, ColourMode::Sum, 400000},
      {"nee", Method::B, ColourMode::Sum, 100000},
      {"links", Method::A, ColourMode::Balance, 100000},
      {"links", Method::B, ColourMode::Balance, 100000},
      {"links", Method::B, ColourMode::Sum, 100000},
      {"links", Method::C, ColourMode::Balance, 100000},
      {"links", Method::D, ColourMode::Balance, 100000},
  };
  Gatherer ref(s, opts("formfactors"));
  for (const Vec3& x : points) {
    const int leaf = ref.locateLeaf(floor, x);
    Estimate r = sampleMany(ref, x, leaf, 20000, 1);
    ASSERT_GT(r.mean.r, 0);
    for (const Cfg& c : cfgs) {
      GatherOptions go = opts(c.e, c.m, c.c);
      go.linkCandidates = c.candidates;
      go.controlTerms = c.control;
      go.lightAreaBeyond = c.areaBeyond;
      go.guide = c.guide;
      Gatherer g(s, go);
      Estimate e = sampleMany(g, x, leaf, c.M, 2);
      if (getenv("RG_VERBOSE"))
        printf("%-12s %s %-8s M=%d cv=%d guide=%g at (%.2f,%.2f): %.5f +- %.5f   ref %.5f +- %.5f\n", c.e.c_str(),
               methodName(c.m), colourName(c.c), c.candidates, c.control, c.guide, x.x, x.z, e.mean.r, e.se.r,
               r.mean.r, r.se.r);
      for (int ch = 0; ch < 3; ++ch)
        EXPECT_NEAR(e.mean[ch], r.mean[ch], 5 * std::hypot(e.se[ch], r.se[ch]))
            << c.e << " " << methodName(c.m) << " " << colourName(c.c) << " at ("
            << x.x << "," << x.z << ") channel " << ch;
    }
  }
}

// A grey image's mean and the standard error of that mean, from its red channel (the three
// channels of a grey scene are one estimate, so they are not averaged as if independent);
// pixels are independent. Returns the mean per-pixel variance of the pixel estimate.
double greyMeanVar(const Image& img, double& mean, double& seMean) {
  double m = 0, v = 0;
  const size_t n = img.rgb.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    m += img.rgb[3 * i];
    v += double(img.stdErr[3 * i]) * img.stdErr[3 * i];
  }
  mean = m / double(n);
  seMean = std::sqrt(v) / double(n);
  return v / double(n);
}

// Furnace: a closed convex box with uniform emission Le and reflectance rho images to
// Le/(1-rho) everywhere. The box is meshed into 8x8 patches per face and linked at patch level,
// where the radiosity solution is exact (every link of a receiver uses the same quadrature
// points, at which the point form factors sum to 1). Then:
//  - 2.3 is exact: the point form factors sum to 1 (float storage: 1e-6 relative);
//  - 2.1 is exact too: L~ is the same constant wherever a hemisphere ray lands;
//  - 2.4 with D agrees per pixel within 5 standard errors;
//  - 2.2 (one of the 384 emitters per sample, by power: heavy-tailed near corners) agrees on
//    the image mean within 5 standard errors of that mean;
//  - 2.4 with D, casting no ray, has a far smaller variance than 2.2.
TEST(Gather, FurnaceImagesToLeOverOneMinusRho) {
  const double rho = 0.5, Le = 1.5, expect = Le / (1 - rho);
  MeshOptions mo;
  mo.maxEdge = 0.125;
  PatchMesh mesh = meshScene(uniformBox(rho, Le), mo);
  ASSERT_EQ(mesh.patches.size(), 384u);
  RadiositySolver s(mesh, patchLevelFurnaceOptions());
  s.solve();
  // Each patch's row sum of form factors is its Gauss rule applied to sum_j F(x -> j) = 1, but
  // near pairs take a higher order than far ones (nearFieldOrder), so the sum is 1 only to the
  // far rule's error. The solution then lies between Le/(1 - rho r_min) and Le/(1 - rho r_max),
  // and the row sums must stay within 1e-5 of 1.
  double rmin = 1, rmax = 1;
  for (int e = 0; e < int(s.elements().size()); ++e) {
    double r = 0;
    for (auto [l, end] = s.linksOf(e); l != end; ++l) r += l->transport();
    rmin = std::min(rmin, r);
    rmax = std::max(rmax, r);
  }
  EXPECT_NEAR(rmin, 1.0, 1e-5);
  EXPECT_NEAR(rmax, 1.0, 1e-5);
  for (const auto& el : s.elements()) {
    ASSERT_GE(el.L.r, Le / (1 - rho * rmin) - 1e-10 * expect);
    ASSERT_LE(el.L.r, Le / (1 - rho * rmax) + 1e-10 * expect);
  }
  auto render = [&](const std::string& e, Method m, int spp) {
    GatherOptions o = opts(e, m);
    o.width = 24;
    o.height = 16;
    o.spp = spp;
    Gatherer g(s, o);
    return g.render();
  };
  for (std::string e : {"formfactors", "hemisphere"}) {
    Image img = render(e, Method::D, 4);
    for (size_t i = 0; i < img.rgb.size(); ++i) ASSERT_NEAR(img.rgb[i], expect, 1e-6 * expect) << e;
  }
  Image d = render("links", Method::D, 64);
  for (size_t i = 0; i < d.rgb.size(); ++i) EXPECT_NEAR(d.rgb[i], expect, 5 * d.stdErr[i] + 1e-6) << i;
  Image nee = render("nee", Method::B, 64);
  double mD, seD, mN, seN;
  const double varD = greyMeanVar(d, mD, seD), varN = greyMeanVar(nee, mN, seN);
  EXPECT_NEAR(mN, expect, 5 * seN);
  EXPECT_NEAR(mD, expect, 5 * seD);
  EXPECT_LT(varD, 0.1 * varN) << "variance 2.4 D " << varD << " vs 2.2 " << varN;
  // nee with more bounces estimates L - Le at each hit by nee again: in the furnace it must
  // still image to Le/(1-rho) (an error in the throughput, say rho^2 for rho, would give
  // Le(1 + rho + rho^3 ...) and fail by far more than 5 standard errors).
  for (int bounces : {2, 3}) {
    GatherOptions o = opts("nee");
    o.width = 24;
    o.height = 16;
    o.spp = 64;
    o.bounces = bounces;
    Gatherer g(s, o);
    double m, se;
    greyMeanVar(g.render(), m, se);
    EXPECT_NEAR(m, expect, 5 * se) << bounces << " bounces";
  }
}

// The unbiased gather (GatherOptions::unbiased) must not depend on L~: on a furnace solved by
// a sweep per solve only (two: L~ = Le (1 + rho + rho^2) = 2.625 instead of Le / (1 - rho) = 3),
// the one-bounce nee images to Le + rho L~ (its emitters, Le, plus L~ - Le), far outside its
// standard errors, and the unbiased gather to 3 within 5 standard errors of its image mean, at
// P = 0.5 and 0.25.
TEST(Gather, UnbiasedGatherIgnoresTheSolutionsError) {
  const double rho = 0.5, Le = 1.5, expect = Le / (1 - rho);
  MeshOptions mo;
  mo.maxEdge = 0.25;
  PatchMesh mesh = meshScene(uniformBox(rho, Le), mo);
  RadiosityOptions ro = patchLevelFurnaceOptions();
  ro.maxIterations = 1;
  RadiositySolver s(mesh, ro);
  s.solve();
  const double Lt = s.elements()[0].L.r;
  for (const auto& el : s.elements()) ASSERT_NEAR(el.L.r, Lt, 1e-3 * Lt) << "uniform";
  ASSERT_LT(Lt, 0.9 * expect) << "the solution is to be far from converged";
  auto mean = [&](double p, double& se) {
    GatherOptions o = opts("nee");
    o.width = 24;
    o.height = 16;
    o.spp = 64;
    o.unbiased = p;
    double m;
    greyMeanVar(Gatherer(s, o).render(), m, se);
    return m;
  };
  double se;
  const double biased = mean(0, se), seB = se;
  EXPECT_NEAR(biased, Le + rho * Lt, 5 * se + 1e-3 * Lt);
  EXPECT_GT(std::abs(biased - expect), 10 * se);
  for (double p : {0.5, 0.25}) {
    const double m = mean(p, se);
    EXPECT_NEAR(m, expect, 5 * se) << "P = " << p;
    std::printf("unbiased P %.2f: mean %.4f se %.4f (one-bounce %.4f se %.4f)\n", p, m, se, biased, seB);
  }
}

// The variance of a pixel's mean, summed over pixels and channels, from the images of seeds 1
// and 2 (half their squared difference); *iid: the same from the images' per-pixel standard
// errors (the sample spread, as for independent samples).
double twoSeedVariance(const RadiositySolver& s, GatherOptions o, double* iid = nullptr) {
  Image img[2];
  for (int k = 0; k < 2; ++k) {
    o.seed = 1 + k;
    img[k] = Gatherer(s, o).render();
  }
  double v = 0, p = 0;
  for (size_t i = 0; i < img[0].rgb.size(); ++i) {
    const double d = double(img[0].rgb[i]) - img[1].rgb[i];
    v += 0.5 * d * d;
    p += 0.5 * (double(img[0].stdErr[i]) * img[0].stdErr[i] + double(img[1].stdErr[i]) * img[1].stdErr[i]);
  }
  if (iid) *iid = p;
  return v;
}

// A closed unit box, its floor of reflectance `floor` and its other faces `walls`, lit by a
// 0.4 x 0.4 lamp just under the ceiling, facing down.
Scene boxWithCeilingLamp(const RGB& walls, const RGB& floor) {
  Scene sc;
  const int w = addMaterial(sc, walls, RGB(0.0), "walls");
  const int f = addMaterial(sc, floor, RGB(0.0), "floor");
  const int lamp = addMaterial(sc, RGB(0.0), RGB(5.0), "lamp");
  const int mats[6] = {w, w, f, w, w, w};
  sc = closedBox(1.0, Vec3(0.0), mats, sc);
  const Vec3 below(0.5, 0.0, 0.5);
  addQuad(sc, Vec3(0.3, 0.999, 0.3), Vec3(0.7, 0.999, 0.3), Vec3(0.7, 0.999, 0.7), Vec3(0.3, 0.999, 0.7), lamp, &below);
  return sc;
}

// The emitter samples of a pixel are stratified (TileRenderer: a pair of their own). A floor
// (rho 0.5) under a square lamp in an otherwise black box is lit only directly, and nothing
// occludes it, so nee's pixel estimate is a smooth light-sampling integral. Independent samples
// make the variance of the pixel mean equal to the reported stdErr^2 (per-sample variance / N):
// over 32 x 32 pixels x 3 channels the ratio of the two seeds' measured variance to it is then
// 1 within about 0.05 (chi-square). Stratified, it must fall far below: at most 0.5. The same
// with the lamp sampled by area (lightAreaBeyond 2: the floor is 3.5 lamp radii away or more),
// whose parallelogram map keeps the pair's strata.
TEST(Gather, EmitterSamplesAreStratifiedOverAPixel) {
  PatchMesh mesh = meshScene(boxWithCeilingLamp(RGB(0.0), RGB(0.5)));
  RadiositySolver s(mesh, patchLevelFurnaceOptions());
  s.solve();
  for (const double areaBeyond : {0.0, 2.0}) {
    GatherOptions o = opts("nee");
    o.lightAreaBeyond = areaBeyond;
    o.camera = lookAt(Vec3(0.5, 0.8, 0.5), Vec3(0.5, 0.0, 0.5), Vec3(0, 0, 1), 40);
    o.width = o.height = 32;
    o.spp = 64;
    double predicted = 0;
    const double measured = twoSeedVariance(s, o, &predicted);
    ASSERT_GT(predicted, 0);
    if (getenv("RG_VERBOSE")) printf("area beyond %g: measured / iid variance %.3f\n", areaBeyond, measured / predicted);
    EXPECT_LT(measured / predicted, 0.5) << "lightAreaBeyond " << areaBeyond;
  }
}

// nee's hemisphere samples per gather sample (GatherOptions::indirectSamples) take strata of
// their own: with M of them, a pixel's N samples draw M N stratified directions. Refining each
// of N strata into M never raises the variance of jittered sampling, so the pixel mean's
// variance is at most 1/M of one sample's at the same N, where all the variance is the
// hemisphere's: the ceiling of a grey box lit by a lamp just under it, facing down (no direct
// light reaches the ceiling). Identical pairs would give a ratio near 1, and M independent
// pairs (not stratified over the pixel) more than 1/M.
TEST(Gather, IndirectSamplesAreStratifiedOverAPixel) {
  PatchMesh mesh = meshScene(boxWithCeilingLamp(RGB(0.5), RGB(0.5)));
  RadiositySolver s(mesh, patchLevelFurnaceOptions());
  s.solve();
  double var[2] = {0, 0};
  const int counts[2] = {1, 4};
  for (int m = 0; m < 2; ++m) {
    GatherOptions o = opts("nee");
    o.guide = 0;
    o.indirectSamples = counts[m];
    o.camera = lookAt(Vec3(0.2, 0.5, 0.2), Vec3(0.2, 1.0, 0.2), Vec3(0, 0, 1), 20);  // ceiling only
    o.width = o.height = 32;
    o.spp = 16;
    var[m] = twoSeedVariance(s, o);
  }
  ASSERT_GT(var[0], 0);
  if (getenv("RG_VERBOSE")) printf("variance with 4 hemisphere samples / with 1: %.3f\n", var[1] / var[0]);
  EXPECT_LT(var[1] / var[0], 0.25);
}

// nee's control variate (GatherOptions::controlTerms): g is L_j - Le_j of the control link j's
// source over its solid angle, found at a hit by the one link that carries it. At leaves all over
// the Cornell box, the cosine-hemisphere estimate of pi g at the hits must equal the analytic
// integral of g cos dw (Lambert); summed over the points, with the integral 1% off it must not.
TEST(Gather, ControlVariateIntegralMatchesItsHemisphereEstimate) {
  PatchMesh mesh = meshScene(loadScene(RG_DATA_DIR "/cornell_box.obj"));
  RadiosityOptions ro;
  ro.eps = 2e-4;
  RadiositySolver s(mesh, ro);
  s.solve();
  GatherOptions o = opts("nee");
  o.controlTerms = 16;
  Gatherer g(s, o);
  const GatherKernel& k = g.kernel();
  const auto& el = k.elements();
  Rng rng(5, 7);
  RayCounts rays;
  double sumA = 0, sumEst = 0, var = 0;
  int points = 0;
  for (int tries = 0; points < 24 && tries < 10000; ++tries) {
    const int leaf = int(rng.next() % uint32_t(el.size()));
    if (!el[leaf].isLeaf() || !el[leaf].Le.isBlack()) continue;
    const LinkTable& tb = k.table(leaf);
    if (tb.control.empty()) continue;
    double b1 = rng.uniform(), b2 = rng.uniform();
    if (b1 + b2 > 1) b1 = 1 - b1, b2 = 1 - b2;
    const Polygon& poly = el[leaf].poly;
    const GatherPoint p{poly.v[0] + b1 * (poly.v[1] - poly.v[0]) + b2 * (poly.v[2] - poly.v[0]), el[leaf].normal, leaf};
    const double A = k.controlIntegral(p, tb).sum();
    ASSERT_GT(A, 0);
    const int M = 40000;
    double s1 = 0, s2 = 0;
    for (int i = 0; i < M; ++i) {
      SampleContext c(rng, rays);
      GatherKernel::CosineHit h;
      const double u1 = rng.uniform(), u2 = rng.uniform();
      const double v = kPi * k.controlValue(tb, k.castCosine(p, u1, u2, c, h) ? k.locateLeaf(h.prim, h.y) : -1).sum();
      s1 += v;
      s2 += v * v;
    }
    const double mean = s1 / M, se2 = std::max(0.0, s2 / M - mean * mean) / M;
    EXPECT_NEAR(mean, A, 5 * std::sqrt(se2) + 1e-9 * A) << "leaf " << leaf;
    sumA += A;
    sumEst += mean;
    var += se2;
    ++points;
  }
  ASSERT_EQ(points, 24);
  const double z = (sumEst - sumA) / std::sqrt(var), zOff = (sumEst - 1.01 * sumA) / std::sqrt(var);
  if (getenv("RG_VERBOSE")) printf("control variate: sum %.6g vs %.6g, z %.2f; integral 1%% off: z %.2f\n", sumEst, sumA, z, zOff);
  EXPECT_LT(std::abs(z), 4.5);
  EXPECT_GT(std::abs(zOff), 4.5) << "too few samples to see the integral 1% off";
}

// Same seed, same image, whatever the thread count; another seed changes it.
TEST(Gather, DeterministicAcrossThreadCounts) {
  PatchMesh mesh = meshScene(occludedScene());
  RadiositySolver s(mesh, RadiosityOptions());
  s.solve();
  Image img[3];
  for (int k = 0; k < 3; ++k) {
    GatherOptions o = opts("links", Method::C);
    o.width = 40;
    o.height = 30;
    o.spp = 4;
    o.tile = 8;
    o.threads = k == 0 ? 1 : 2;
    o.seed = k == 2 ? 7 : 1;
    o.hitSamples = 3;
    Gatherer g(s, o);
    img[k] = g.render();
  }
  EXPECT_EQ(img[0].rgb, img[1].rgb);
  EXPECT_EQ(img[0].stdErr, img[1].stdErr);
  EXPECT_NE(img[0].rgb, img[2].rgb);
}

// The cost of choosing j does not grow with spp: one table per receiving leaf that is hit,
// built once and shared by every sample, pixel and thread; a second render reuses them all.
TEST(Gather, SamplingTablesAreBuiltOncePerLeaf) {
  PatchMesh mesh = meshScene(occludedScene());
  RadiosityOptions ro;
  ro.eps = 2e-4;  // a coarse solution: far fewer leaves than the 16,384 samples, so reuse shows
  RadiositySolver s(mesh, ro);
  s.solve();
  GatherOptions o = opts("links");
  o.width = 16;
  o.height = 16;
  o.spp = 64;
  Gatherer g(s, o);
  g.render();
  const uint64_t built = g.stats().tablesBuilt;
  EXPECT_GT(built, 0u);
  EXPECT_LE(built, uint64_t(s.stats().leaves));
  EXPECT_LT(built, g.stats().samples / 10);
  g.render();
  EXPECT_EQ(g.stats().tablesBuilt, built);
}

TEST(Gather, BadOptionsAreErrors) {
  PatchMesh mesh = meshScene(uniformBox(0.5, 1.0));
  RadiositySolver s(mesh, RadiosityOptions());
  s.solve();
  GatherOptions o = opts("links");
  o.spp = 0;
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("links");
  o.camera.target = o.camera.eye;
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("links");
  o.camera.fovyDeg = 180;
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("links");
  o.width = 0;
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("links");
  o.spp = 1 << 20;
  o.hitSamples = 1 << 10;  // 2^30 samples per pixel: refused, not overflowed
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("links");
  o.hitSamples = 0;
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("nee");
  o.indirectSamples = 0;
  EXPECT_THROW(Gatherer(s, o), Error);
  o = opts("nee");
  o.spp = 1 << 16;
  o.hitSamples = 1 << 4;
  o.indirectSamples = 1 << 5;  // 2^25 direction pairs a pixel: refused, not overflowed
  EXPECT_THROW(Gatherer(s, o), Error);
  o.estimator = "links";  // which takes one pair a sample
  EXPECT_NO_THROW(Gatherer::validate(o));
  o = opts("nee");
  for (double p : {-0.1, 0.95, std::nan("")}) {
    o.unbiased = p;  // past 0.9 a path's expected length and variance grow without need
    EXPECT_THROW(Gatherer::validate(o), Error) << p;
  }
  o.unbiased = 0.5;
  EXPECT_NO_THROW(Gatherer::validate(o));
  o.estimator = "links";  // the continuation is nee's
  EXPECT_THROW(Gatherer::validate(o), Error);
  EXPECT_THROW(findEstimator("nope"), Error);
  EXPECT_THROW(parseMethod("E"), Error);
  EXPECT_EQ(parseMethod("c"), Method::C);
}

// Point location in the element quadtrees (quads and triangles): for random points on every
// patch the leaf found contains the point (to rounding: 1e-9 of the scene size).
TEST(Gather, LocateLeafFindsTheContainingLeaf) {
  Scene sc = occludedScene();
  // A triangle patch too, refined: a slanted triangle in front of the back wall.
  const Vec3 front(0.5, 0.5, 0.0);
  int base = static_cast<int>(sc.vertices.size());
  sc.vertices.insert(sc.vertices.end(), {Vec3(0.2, 0.1, 0.9), Vec3(0.8, 0.15, 0.95), Vec3(0.5, 0.8, 0.85)});
  sc.faces.push_back({{base, base + 1, base + 2}, 0, 0});
  if (glm::dot(glm::cross(sc.vertices[base + 1] - sc.vertices[base], sc.vertices[base + 2] - sc.vertices[base]),
               front - sc.vertices[base]) < 0)
    std::swap(sc.faces.back().vertices[1], sc.faces.back().vertices[2]);
  PatchMesh mesh = meshScene(sc);
  RadiosityOptions ro;
  ro.eps = 1e-4;
  RadiositySolver s(mesh, ro);
  s.solve();
  ASSERT_GE(s.stats().maxLevel, 3);
  Gatherer g(s, opts("links"));
  Rng rng(9, 9);
  int checked = 0, deep = 0;
  for (int p = 0; p < s.stats().patches; ++p) {
    const Element& pe = s.elements()[p];
    for (int i = 0; i < 400; ++i) {
      Vec3 y = pe.poly.sampleUniform(rng.uniform(), rng.uniform());
      int leaf = g.locateLeaf(p, y);
      const Element& le = s.elements()[leaf];
      ASSERT_TRUE(le.isLeaf());
      ASSERT_EQ(le.patch, p);
      double inside = HUGE_VAL;
      for (int k = 0; k < le.poly.n; ++k) {
        Vec3 e = le.poly.v[(k + 1) % le.poly.n] - le.poly.v[k];
        inside = std::min(inside, glm::dot(glm::cross(e, y - le.poly.v[k]), le.normal) / glm::length(e));
      }
      ASSERT_GE(inside, -1e-9) << "patch " << p << " leaf " << leaf;
      ++checked;
      deep += le.level >= 2;
    }
  }
  EXPECT_GT(deep, checked / 10);
}

// Radiosity display (2.5): flat and Gouraud images of the uniform furnace solution are the
// constant itself; and Gouraud shading is continuous: for every pair of leaves of one input
// face sharing a whole edge, the two interpolations agree at the edge's midpoint (to 1e-9
// relative: both are the same two vertex averages, interpolated linearly along the edge).
TEST(Gather, RadiosityDisplayFlatAndGouraud) {
  const double rho = 0.5, Le = 1.5, expect = Le / (1 - rho);
  {
    PatchMesh mesh = meshScene(uniformBox(rho, Le));
    RadiositySolver s(mesh, patchLevelFurnaceOptions());
    s.solve();
    for (std::string e : {"flat", "gouraud"}) {
      GatherOptions o = opts(e);
      o.width = 16;
      o.height = 12;
      o.spp = 4;
      Gatherer g(s, o);
      Image img = g.render();
      for (float v : img.rgb) ASSERT_NEAR(v, expect, 1e-6 * expect) << e;
      EXPECT_EQ(g.stats().shadowRays + g.stats().hemisphereRays, 0u);
    }
  }
  PatchMesh mesh = meshScene(loadObj(RG_DATA_DIR "/cornell_box.obj"));
  RadiositySolver s(mesh, RadiosityOptions());
  s.solve();
  Gatherer g(s, opts("gouraud"));
  const auto& el = s.elements();
  std::map<std::tuple<int, long long, long long, long long, long long, long long, long long>, int> edges;
  auto key = [](const Vec3& v) { return std::array<long long, 3>{std::llround(v.x * 1e6), std::llround(v.y * 1e6), std::llround(v.z * 1e6)}; };
  Rng rng(1, 1);
  RayCounts rays;
  int pairs = 0, differ = 0;
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    const Polygon& p = el[i].poly;
    for (int k = 0; k < p.n; ++k) {
      auto a = key(p.v[k]), b = key(p.v[(k + 1) % p.n]);
      if (b < a) std::swap(a, b);
      auto t = std::make_tuple(s.patchSourceFace(el[i].patch), a[0], a[1], a[2], b[0], b[1], b[2]);
      auto it = edges.find(t);
      if (it == edges.end()) { edges[t] = static_cast<int>(i); continue; }
      const int jdx = it->second;
      const Vec3 mid = 0.5 * (p.v[k] + p.v[(k + 1) % p.n]);
      SampleContext c(rng, rays);
      RGB va = g.radiance(GatherPoint{mid, el[i].normal, static_cast<int>(i)}, c);
      RGB vb = g.radiance(GatherPoint{mid, el[jdx].normal, jdx}, c);
      ++pairs;
      for (int c = 0; c < 3; ++c)
        if (std::abs(va[c] - vb[c]) > 1e-9 * std::max(1.0, std::abs(va[c]))) ++differ;
    }
  }
  EXPECT_GT(pairs, 100);
  EXPECT_EQ(differ, 0);
}

// The gather is scale- and position-free: the furnace box at 1e-3 and 1e4 scene units, moved
// far from the origin, images to Le/(1-rho) with 2.3 (exact: 1e-6 relative) and with 2.4 B
// within 5 standard errors per pixel value (no self-shadowing from offsets at any scale).
TEST(Gather, FurnaceAtAnyScaleAndPosition) {
  const double rho = 0.5, Le = 1.5, expect = Le / (1 - rho);
  for (double scale : {1e-3, 1e4}) {
    const Vec3 o(3e3 * scale, -2e3 * scale, 1e3 * scale);
    PatchMesh mesh = meshScene(uniformBox(rho, Le, scale, o));
    RadiositySolver s(mesh, patchLevelFurnaceOptions());
    s.solve();
    for (std::string e : {"formfactors", "links"}) {
      GatherOptions g = opts(e, Method::B);
      g.camera.eye = o + scale * Vec3(0.5, 0.5, 0.05);
      g.camera.target = o + scale * Vec3(0.5, 0.5, 1.0);
      g.width = 12;
      g.height = 8;
      g.spp = e == "formfactors" ? 1 : 64;
      Gatherer gg(s, g);
      Image img = gg.render();
      for (size_t i = 0; i < img.rgb.size(); ++i) {
        const double tol = e == "formfactors" ? 1e-6 * expect : 5 * img.stdErr[i] + 1e-6;
        ASSERT_NEAR(img.rgb[i], expect, tol) << e << " scale " << scale << " value " << i;
      }
    }
  }
}

// The Cornell box scaled by 1e-3 and 1e4 and moved 1e5 away renders the unit-scale image (same
// seed): every threshold is relative to the scene's size, so the random decisions are the same
// and the images agree to rounding, except where a float comparison flips a link's class (at
// 1e-3, 2 of 22 k links; measured rel. RMSE 1.7e-5 there, 8e-7 at 1e4). The bound: far below
// the images' own noise (a tenth of the median pixel's), which a size-dependent threshold that
// changed the solution would not meet.
// The same image at any scale and position: the camera samples and the hemisphere directions
// are the same, so the images differ only where a ray meets an edge differently. With the guided
// hemisphere (GatherOptions::guide) the directions follow grids measured by rays over elements,
// whose hierarchy differs slightly between the scaled solutions (the refinement's float ties),
// so the images are independent draws: they must then differ as two draws do, by about sqrt 2
// times the noise (measured: 1.5 times the median per-pixel standard error), not by a failed ray
// offset's black or bright pixels (10 times and more).
TEST(Gather, CornellBoxAtAnyScaleAndPosition) {
  const Scene base = loadScene(RG_DATA_DIR "/cornell_box.obj");
  for (const double guide : {0.0, GatherOptions().guide}) {
  auto render = [&](double k, Vec3 shift, double& noise) {
    Scene sc = base;
    for (Vec3& v : sc.vertices) v = v * k + shift;
    sc.camera->eye = sc.camera->eye * k + shift;
    sc.camera->target = sc.camera->target * k + shift;
    const PatchMesh mesh = meshScene(sc);
    RadiositySolver s(mesh, RadiosityOptions());
    s.solve();
    GatherOptions g;
    g.camera = *sc.camera;
    g.width = g.height = 48;
    g.spp = 4;
    g.guide = guide;
    Gatherer gg(s, g);
    const Image img = gg.render();
    // The noise: the median per-pixel standard error over the mean (the lamp's edge pixels have
    // huge ones, which a mean would let dominate).
    std::vector<float> se = img.stdErr;
    std::nth_element(se.begin(), se.begin() + se.size() / 2, se.end());
    double m = 0;
    for (float v : img.rgb) m += v;
    noise = se[se.size() / 2] / (m / img.rgb.size());
    return img;
  };
  double noise = 0, n2 = 0;
  const Image unit = render(1.0, Vec3(0.0), noise);
  ASSERT_GT(noise, 0.0);
  for (auto [k, shift] : {std::pair{1e-3, Vec3(0.0)}, std::pair{1e4, Vec3(0.0)}, std::pair{1.0, Vec3(1e5, -1e5, 1e5)}}) {
    const Image img = render(k, shift, n2);
    double d2 = 0, m = 0;
    for (size_t i = 0; i < img.rgb.size(); ++i) {
      d2 += double(img.rgb[i] - unit.rgb[i]) * (img.rgb[i] - unit.rgb[i]);
      m += unit.rgb[i];
    }
    const double rel = std::sqrt(d2 / img.rgb.size()) / (m / img.rgb.size());
    if (getenv("RG_VERBOSE"))
      printf("guide %g scale %g shift %g: rel RMSE %.3g (noise %.3g)\n", guide, k, shift.x, rel, noise);
    EXPECT_LT(rel, (guide > 0 ? 3.0 : 0.1) * noise) << "guide " << guide << " scale " << k << " shift " << shift.x;
  }
  }
}

// The gather takes a solution, not a solver: a solution restored from the solver's elements and
// links (as the VTK pipeline and files do, with no solver built) renders the identical image.
TEST(GatherSolution, RestoredSolutionRendersTheSameImage) {
  PatchMesh mesh = meshScene(loadScene(RG_DATA_DIR "/cornell_box.obj"));
  RadiositySolver s(mesh, RadiosityOptions());
  s.solve();
  RadiositySolution restored = RadiositySolution::restore(mesh, s.elements(), s.links());
  EXPECT_EQ(restored.elements().size(), s.elements().size());
  EXPECT_EQ(restored.links().size(), s.links().size());
  for (const char* e : {"links", "nee", "gouraud"}) {
    GatherOptions o = opts(e, Method::D);
    o.width = 24;
    o.height = 20;
    o.spp = 4;
    Image a = Gatherer(s, o).render();
    Image b = Gatherer(restored, o).render();
    ASSERT_EQ(a.rgb.size(), b.rgb.size());
    for (size_t i = 0; i < a.rgb.size(); ++i) ASSERT_EQ(a.rgb[i], b.rgb[i]) << e << " value " << i;
  }
  // and bad data is refused, with no solver involved
  std::vector<Element> el = s.elements();
  el[0].parent = 3;
  EXPECT_THROW(RadiositySolution::restore(mesh, el, s.links()), Error);
}

namespace {
// The whole renderer, not single points: the pixel strata, the gather strata and the link
// choice interact there (method B was biased by 0.4% in the occluded room when a sample's link
// stratum and its direction pair shared an index; the point tests above draw both freely and
// could not see it).
//
// Heavy-tail-robust comparison of two images of the same scene: the image is cut into tiles of
// 8x8 pixels, and each tile's mean difference d_t = mean(a) - mean(b) is one batch. The batches
// are independent (disjoint pixels, independent random streams) with mean 0 if both estimators
// are unbiased, whatever the tile shows. z = mean(d) / (sd(d) / sqrt(T)).
struct Agreement { double relDiff, relSe, z; };
Agreement compareImages(const Image& a, const Image& b) {
  const int W = a.width, H = a.height, T = 8;
  std::vector<double> d;
  double meanB = 0;
  for (int ty = 0; ty + T <= H; ty += T)
    for (int tx = 0; tx + T <= W; tx += T) {
      double s = 0;
      for (int y = ty; y < ty + T; ++y)
        for (int x = tx; x < tx + T; ++x)
          for (int c = 0; c < 3; ++c) {
            const size_t i = 3 * (size_t(y) * W + x) + c;
            s += a.rgb[i] - b.rgb[i];
            meanB += b.rgb[i];
          }
      d.push_back(s / (T * T));
    }
  const double n = double(d.size());
  meanB /= n * T * T;
  double m = 0, v = 0;
  for (double x : d) m += x / n;
  for (double x : d) v += (x - m) * (x - m) / (n - 1);
  const double se = std::sqrt(v / n);
  return {m / meanB, se / meanB, m / se};
}

void expectImageMeansAgree(const PatchMesh& mesh, const Camera& cam, int size,
                           RadiosityOptions::Clustering clustering = RadiosityOptions::Clustering::Off) {
  RadiosityOptions ro;
  ro.threads = 2;
  ro.clustering = clustering;
  RadiositySolver s(mesh, ro);
  s.solve();
  ASSERT_GT(s.stats().linksPartial, 0) << "the scene must have partly occluded links";
  if (clustering == RadiosityOptions::Clustering::On)
    ASSERT_GT(s.stats().clusterLinks, s.stats().links / 4) << "the solution must have many cluster links";
  if (getenv("RG_VERBOSE"))
    printf("%d patches, %d links, %d from clusters\n", s.stats().patches, s.stats().links, s.stats().clusterLinks);
  auto render = [&](const RadiositySolution& sol, const std::string& e, Method m, ColourMode c, int spp, int K,
                    uint64_t seed, int maxRejection = 16, int candidates = 0, int control = 0,
                    double areaBeyond = GatherOptions().lightAreaBeyond, double guide = GatherOptions().guide,
                    double guideFloor = GatherOptions().guideFloor, int indirect = GatherOptions().indirectSamples) {
    GatherOptions o = opts(e, m, c);
    o.guide = guide;
    o.guideFloor = guideFloor;
    o.indirectSamples = indirect;
    o.maxRejection = maxRejection;
    o.linkCandidates = candidates;
    o.controlTerms = control;
    o.lightAreaBeyond = areaBeyond;
    o.camera = cam;
    o.width = o.height = size;
    o.spp = spp;
    o.hitSamples = K;
    o.seed = seed;
    o.threads = 2;
    Gatherer g(sol, o);
    return g.render();
  };
  // Each pixel's emitted part: the flat display of a solution whose radiance is Le, through the
  // same camera samples (same seed and spp). A pdf 1% off scales the rest, the gathered part.
  std::vector<Element> emitting = s.solution().elements();
  for (Element& e : emitting) e.L = e.Le;
  const RadiositySolution le = RadiositySolution::restore(mesh, emitting, s.solution().links());
  const Image emitted = render(le, "flat", Method::B, ColourMode::Sum, 64, 1, 7);
  // NEE is the reference: it shares no table, stratum or sampler with the link estimator.
  // One seed for all: the camera samples (64 per pixel) are then the same in every image, and
  // the pixel-footprint noise (the edges of the lights) cancels in the differences. The gather
  // draws differ, so each difference still has its estimator's own noise, which sd(d) measures.
  // Its hemisphere is the cosine one (guide 0) with one sample (the paper's NEE): the guided
  // one draws on grids of its own, and several hemisphere samples on strata of their own.
  const Image ref = render(s.solution(), "nee", Method::B, ColourMode::Sum, 64, 1, 7, 16, 0, 0,
                           GatherOptions().lightAreaBeyond, 0.0, GatherOptions().guideFloor, 1);
  // Gather samples per camera sample K: 1 or 4 (K shares the camera ray and the samplers); the
  // hemisphere, far noisier, 16. Not
  // here: formfactors, which
  // draws no stratum and no pixel pair (its point test above covers it) and costs a sum over
  // every link per sample.
  // Method C with one try per sample (maxRejection 1): a link accepts with probability
  // PSA(j)/PSA(box), often under a half, so most terms take C's fall-back, an independent
  // method-B draw, and the image must still agree (the fall-back is unbiased only if it is
  // taken exactly when no try hit).
  // And the link choice resampled from 8 candidates by point contribution (linkCandidates).
  // nee with control variates (controlTerms) shares the reference's samples at K = 1, so the
  // difference is the control's own: its analytic integral minus its value at the hits.
  // And emitters sampled by solid angle only (lightAreaBeyond 0; the default samples them by area
  // beyond 2 radii), with and without shared hits.
  // nee's guided hemisphere (the default, GatherOptions::guide) at K = 1 and 4, and with 20
  // times the default's rays (larger grids, finer regions) and a tenth of its floor.
  // nee's hemisphere samples per gather sample (indirectSamples): the default (4) in every nee
  // row, and 1 and 7 (a count whose strata are not a square grid) with the guide.
  struct Cfg {
    std::string e; Method m; ColourMode c; int spp, K, maxRejection = 16, candidates = 0, control = 0;
    double areaBeyond = GatherOptions().lightAreaBeyond;
    double guide = GatherOptions().guide, guideFloor = GatherOptions().guideFloor;
    int indirect = GatherOptions().indirectSamples;
  };
  const double kGuide = GatherOptions().guide, kFloor = GatherOptions().guideFloor;
  const double kArea = GatherOptions().lightAreaBeyond;
  const Cfg cfgs[] = {
      {"nee", Method::B, ColourMode::Sum, 64, 1}, {"nee", Method::B, ColourMode::Sum, 64, 1, 16, 0, 0, kArea, 2.0, 0.025},
      {"nee", Method::B, ColourMode::Sum, 64, 1, 16, 0, 0, 0.0}, {"mis", Method::B, ColourMode::Sum, 64, 4, 16, 0, 0, 0.0},
      {"nee", Method::B, ColourMode::Sum, 64, 1, 16, 0, 16}, {"nee", Method::B, ColourMode::Sum, 64, 4, 16, 0, 64},
      {"links", Method::C, ColourMode::Balance, 64, 1, 1},
      {"links", Method::B, ColourMode::Balance, 64, 1, 16, 8},
      {"links", Method::A, ColourMode::Balance, 64, 1}, {"links", Method::B, ColourMode::Balance, 64, 1},
      {"links", Method::B, ColourMode::Sum, 64, 1},     {"links", Method::C, ColourMode::Balance, 64, 1},
      {"links", Method::D, ColourMode::Balance, 64, 1}, {"links", Method::B, ColourMode::Balance, 64, 4},
      {"links", Method::C, ColourMode::Sum, 64, 4},     {"hemisphere", Method::B, ColourMode::Sum, 64, 16},
      {"nee", Method::B, ColourMode::Sum, 64, 4},     {"mis", Method::B, ColourMode::Balance, 64, 1},
      {"mis", Method::B, ColourMode::Sum, 64, 4},
      {"nee", Method::B, ColourMode::Sum, 64, 1, 16, 0, 0, kArea, kGuide, kFloor, 1},
      {"nee", Method::B, ColourMode::Sum, 64, 4, 16, 0, 0, kArea, kGuide, kFloor, 7},
  };
  for (const Cfg& c : cfgs) {
    Image img = render(s.solution(), c.e, c.m, c.c, c.spp, c.K, 7, c.maxRejection, c.candidates, c.control,
                       c.areaBeyond, c.guide, c.guideFloor, c.indirect);
    const Agreement a = compareImages(img, ref);
    if (getenv("RG_VERBOSE"))
      printf("%-12s %s %-8s K=%d tries=%d M=%d cv=%d area>%g guide %g indirect %d: mean %+.4f%% +- %.4f%% (z %+.2f)\n",
             c.e.c_str(), methodName(c.m), colourName(c.c), c.K, c.maxRejection, c.candidates, c.control,
             c.areaBeyond, c.guide, c.indirect, 100 * a.relDiff, 100 * a.relSe, a.z);
    // 4.5 standard errors: a false failure has probability 7e-6 per comparison.
    EXPECT_LT(std::abs(a.z), 4.5) << c.e << " " << methodName(c.m) << " " << colourName(c.c) << " K=" << c.K
                                  << ": image mean off by " << 100 * a.relDiff << "% +- " << 100 * a.relSe << "%";
    // Power: the same image with its pdf off by 1% (every estimate 1% too large) must fail.
    for (size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = emitted.rgb[i] + 1.01f * (img.rgb[i] - emitted.rgb[i]);
    const double zOff = compareImages(img, ref).z;
    if (getenv("RG_VERBOSE")) printf("    with the pdf 1%% off: z %+.2f\n", zOff);
    EXPECT_GT(std::abs(zOff), 4.5)
        << c.e << " " << methodName(c.m) << ": too few samples to see a pdf 1% off";
  }
}
} // namespace

// Every estimator and method, at the default solve, renders the same image mean as NEE in the
// closed two-light room with a free-standing partition and a table of thin boxes (Data/).
TEST(GatherImages, EveryEstimatorAgreesOnTheOccludedRoom) {
  Scene sc = loadScene(RG_DATA_DIR "/occluded_room.obj");
  ASSERT_TRUE(sc.camera.has_value());
  expectImageMeansAgree(meshScene(sc), *sc.camera, 128);
}

// The same on the closed box with a ceiling light and a floating blocker (partly visible links
// on the floor), seen from inside.
TEST(GatherImages, EveryEstimatorAgreesOnTheBlockedBox) {
  MeshOptions mo;
  mo.maxEdge = 0.25;
  expectImageMeansAgree(meshScene(occludedScene(), mo), opts("nee").camera, 128);
}

// Clustered solutions: links from clusters of patches are sampled by choosing a patch by
// area x radiance (GatherKernel::clusterPatch), so every estimator must still agree with NEE,
// which reads the solution only where its hemisphere rays land.
TEST(GatherImages, EveryEstimatorAgreesOnAClusteredOccludedRoom) {
  Scene sc = loadScene(RG_DATA_DIR "/occluded_room.obj");
  ASSERT_TRUE(sc.camera.has_value());
  MeshOptions mo;  // finer patches than the default, so that most links start from clusters
  mo.maxEdge = sc.bounds().diagonal() / 25;
  expectImageMeansAgree(meshScene(sc, mo), *sc.camera, 128, RadiosityOptions::Clustering::On);
}

TEST(GatherImages, EveryEstimatorAgreesOnAClusteredBlockedBox) {
  MeshOptions mo;
  mo.maxEdge = 0.1;
  expectImageMeansAgree(meshScene(occludedScene(), mo), opts("nee").camera, 128, RadiosityOptions::Clustering::On);
}

// And on the Cornell box (not occluded much, but its light hangs just below the ceiling).
TEST(GatherImages, EveryEstimatorAgreesOnTheCornellBox) {
  Scene sc = loadScene(RG_DATA_DIR "/cornell_box.obj");
  ASSERT_TRUE(sc.camera.has_value());
  expectImageMeansAgree(meshScene(sc), *sc.camera, 128);
}
