#include "Error.h"
#include "geometry/FormFactor.h"
#include "scene/Meshing.h"
#include "radiosity/Radiosity.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <cmath>
#include <map>
#include <memory>
#include <cstdio>

using namespace rg;
using namespace rgtest;

namespace {
// Sum of F*vis over the links of element e and of all its ancestors: the closure of the
// hierarchical operator at e. In a closed empty box it is 1 up to quadrature error.
double closure(const RadiositySolver& s, int e) {
  double c = 0;
  for (int a = e; a >= 0; a = s.elements()[a].parent) {
    auto [b, end] = s.linksOf(a);
    for (auto* l = b; l != end; ++l) c += l->transport();
  }
  return c;
}

RadiosityOptions fastOptions() {
  RadiosityOptions o;
  o.eps = 1e-3;
  o.tolerance = 1e-10;
  o.maxIterations = 2000;
  return o;
}

// No refinement (patch-level links only), iterated to a relative change of 1e-14.
RadiosityOptions patchLevelOptions() {
  RadiosityOptions o = fastOptions();
  o.eps = 1e30;
  o.tolerance = 1e-14;
  return o;
}
} // namespace

// Furnace, uniform emission, patch-level links: a closed box with reflectance rho and emission
// E everywhere has L = E/(1 - rho) on every element. All links of a receiver use the same
// quadrature points, where the exact point form factors to the other faces sum to 1, so
// closure holds to the rounding of the link store, which keeps F as a float (24-bit mantissa):
// the 5 links' F sum to 1 within 5 * 2^-24 = 3e-7, and L = E / (1 - rho sum F) is then within
// rho / (1 - rho) * 3e-7 = 4.5e-7 of E / (1 - rho) relative, plus the stopping tolerance
// (relative change 1e-14 left: < 1e-13 relative with the geometric tail rho/(1-rho)). (A patch
// has no ancestors, so the closure correction, which is per leaf below a patch, leaves it.)
TEST(Radiosity, FurnaceUniformEmissionPatchLevel) {
  const double rho = 0.6, E = 2.0;
  PatchMesh mesh = meshScene(uniformBox(rho, E, 3.0, Vec3(-1, 2, 5)));
  RadiositySolver s(mesh, patchLevelOptions());
  s.solve();
  ASSERT_TRUE(s.stats().converged);
  ASSERT_EQ(s.stats().elements, 6);
  for (const auto& el : s.elements())
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(el.L[c], E / (1 - rho), 5e-7 * E / (1 - rho));
}

// Furnace, uniform emission, refined hierarchy. A leaf gathers over its own links and its
// ancestors' links, whose form factors are averages over the larger ancestor: the closure
// C_e of the hierarchical operator at a leaf is no longer exactly 1 (that is the
// discretisation error of hierarchical radiosity, largest in corners, and the final gather
// removes it). The maximum principle bounds every leaf by E/(1 - rho*Cmin) .. E/(1 - rho*Cmax),
// with C measured from the link store: this checks gather and push-pull exactly. The
// area-weighted mean must approach E/(1-rho) as eps falls.
TEST(Radiosity, FurnaceUniformEmissionRefined) {
  const double rho = 0.6, E = 2.0;
  PatchMesh mesh = meshScene(uniformBox(rho, E, 3.0, Vec3(-1, 2, 5)));
  double meanDev[2];
  int k = 0;
  for (double eps : {1e-3, 1e-4}) {
    RadiosityOptions o = fastOptions();
    o.eps = eps;
    RadiositySolver s(mesh, o);
    s.solve();
    ASSERT_TRUE(s.stats().converged);
    ASSERT_GT(s.stats().elements, 6);
    double cmin = 1e9, cmax = -1e9, mean = 0, area = 0;
    for (size_t e = 0; e < s.elements().size(); ++e) {
      const Element& el = s.elements()[e];
      if (!el.isLeaf()) continue;
      double c = closure(s, static_cast<int>(e));
      cmin = std::min(cmin, c);
      cmax = std::max(cmax, c);
      mean += el.L.r * el.area;
      area += el.area;
    }
    ASSERT_LT(rho * cmax, 1.0);
    const double lo = E / (1 - rho * cmin), hi = E / (1 - rho * cmax);
    const double tol = 1e-8 * hi;  // stopped at relative change 1e-10
    for (const auto& el : s.elements()) {
      if (!el.isLeaf()) continue;
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(el.L[c], lo - tol);
        EXPECT_LE(el.L[c], hi + tol);
      }
    }
    meanDev[k++] = std::abs(mean / area - E / (1 - rho)) / (E / (1 - rho));
  }
  EXPECT_LT(meanDev[0], 1e-2);
  EXPECT_LT(meanDev[1], meanDev[0]);
}

// Furnace, uneven emission: only one face emits. Summing L_i = E_i + rho sum_j F_ij L_j over
// the faces with weights A_i gives (1-rho) sum A L = sum A E + rho sum_j A_j L_j (c_j - 1),
// with the column closure c_j = sum_i A_i F_ij / A_j (= 1 with reciprocity and closure). So
// the area-weighted mean is mean(E)/(1-rho) within rho/(1-rho) * max|c_j - 1| * max L,
// measured here from the links (patch level: the form factors' quadrature error only).
TEST(Radiosity, FurnaceUnevenEmissionMean) {
  const double rho = 0.5;
  Scene sc;
  int dark = addMaterial(sc, RGB(rho), RGB(0.0));
  int lit = addMaterial(sc, RGB(rho), RGB(3.0, 1.5, 0.75));
  const int mats[6] = {dark, dark, lit, dark, dark, dark};
  PatchMesh mesh = meshScene(closedBox(1.0, Vec3(0.0), mats, sc));
  RadiositySolver s(mesh, patchLevelOptions());
  s.solve();
  ASSERT_TRUE(s.stats().converged);
  std::vector<double> col(6, 0.0);
  for (const auto& l : s.links()) col[l.source] += s.elements()[l.receiver].area * l.transport();
  double defect = 0;
  for (int j = 0; j < 6; ++j) defect = std::max(defect, std::abs(col[j] / s.elements()[j].area - 1));
  EXPECT_LT(defect, 1e-2);  // order-3 quadrature next to shared edges
  RGB sum(0.0), maxL(0.0);
  double area = 0;
  for (const auto& el : s.elements()) {
    sum += el.L * el.area;
    area += el.area;
    for (int c = 0; c < 3; ++c) maxL[c] = std::max(maxL[c], el.L[c]);
  }
  const RGB meanE = RGB(3.0, 1.5, 0.75) * (1.0 / 6.0);
  for (int c = 0; c < 3; ++c) {
    double expect = meanE[c] / (1 - rho);
    EXPECT_NEAR(sum[c] / area, expect, rho / (1 - rho) * defect * maxL[c] + 1e-12);
  }
  // The emitting face is brighter than the rest, so the solution is really uneven.
  EXPECT_GT(s.elements()[2].L.r, 2.0 * s.elements()[0].L.r);
}

// Reciprocity of the link estimates: where both (r<-s) and (s<-r) exist, A_r F_rs = A_s F_sr
// up to the quadrature error of each, estimated as |F(order q) - F(order 8)|.
TEST(Radiosity, LinkReciprocity) {
  PatchMesh mesh = meshScene(uniformBox(0.5, 1.0));
  RadiosityOptions o = fastOptions();
  RadiositySolver s(mesh, o);
  s.solve();
  const auto& el = s.elements();
  std::map<std::pair<int, int>, const Link*> byPair;
  for (const auto& l : s.links()) byPair[{l.receiver, l.source}] = &l;
  int checked = 0;
  for (const auto& [k, l] : byPair) {
    auto it = byPair.find({k.second, k.first});
    if (it == byPair.end() || k.first > k.second) continue;
    const Link* m = it->second;
    const Element& r = el[l->receiver];
    const Element& q = el[l->source];
    double errR = std::abs(l->F - formFactorPolygonPolygon(r.poly, q.poly, 8));
    double errQ = std::abs(m->F - formFactorPolygonPolygon(q.poly, r.poly, 8));
    double lhs = r.area * l->F, rhs = q.area * m->F;
    EXPECT_NEAR(lhs, rhs, 2 * (r.area * errR + q.area * errQ) + 1e-14 * (lhs + rhs));
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

// Reciprocity of the visibility estimates through a blocker: both directions' visibility
// estimates agree within their sampling error (16 stratified rays each; binomial bound,
// 4 sigma, on the difference of two estimates).
TEST(Radiosity, VisibilityReciprocityWithinSamplingError) {
  Scene sc = uniformBox(0.5, 0.0);
  addQuad(sc, Vec3(0.3, 0.3, 0.5), Vec3(0.7, 0.3, 0.5), Vec3(0.7, 0.7, 0.5), Vec3(0.3, 0.7, 0.5), 0);
  sc.materials[0].emission = RGB(1.0);
  PatchMesh mesh = meshScene(sc);
  RadiosityOptions o = fastOptions();
  o.eps = 1e9;  // no refinement: patch-level links only
  RadiositySolver s(mesh, o);
  s.solve();
  std::map<std::pair<int, int>, const Link*> byPair;
  for (const auto& l : s.links()) byPair[{l.receiver, l.source}] = &l;
  const Link* fc = byPair.at({4, 5});  // z=0 floor <- z=1 ceiling, through the blocker
  const Link* cf = byPair.at({5, 4});
  EXPECT_EQ(fc->cls, VisClass::Partial);
  EXPECT_EQ(cf->cls, VisClass::Partial);
  double v = 0.5 * (fc->vis + cf->vis);
  EXPECT_NEAR(fc->vis, cf->vis, 4 * std::sqrt(2 * v * (1 - v) / 16) + 1e-9);
  EXPECT_LT(v, 0.95);
}

// Convergence and energy balance: in a closed box every watt emitted is absorbed, so at
// convergence sum (1 - rho) * pi * Lin * A over the leaves equals the emitted power, up to
// the closure error (< 5e-3, see above) and the stopping tolerance. Stopping at a relative
// change r leaves at most r * rho/(1 - rho) of the power to come (geometric series).
TEST(Radiosity, ConvergenceAndEnergyBalance) {
  Scene sc;
  int a = addMaterial(sc, RGB(0.7, 0.5, 0.3), RGB(0.0));
  int b = addMaterial(sc, RGB(0.2, 0.4, 0.6), RGB(0.0));
  int lit = addMaterial(sc, RGB(0.5), RGB(5.0, 4.0, 3.0));
  const int mats[6] = {a, b, a, lit, b, a};
  PatchMesh mesh = meshScene(closedBox(1.0, Vec3(0.0), mats, sc));
  RadiosityOptions o = fastOptions();
  RadiositySolver fine(mesh, o);
  fine.solve();
  ASSERT_TRUE(fine.stats().converged);
  EXPECT_LT(fine.stats().lastRelChange, o.tolerance);

  // Energy balance, per channel.
  const auto& el = fine.elements();
  RGB absorbed(0.0), emitted(0.0);
  for (size_t e = 0; e < el.size(); ++e) {
    if (!el[e].isLeaf()) continue;
    // The leaf's Lin and its ancestors', with the closure scales (leafGather sums them).
    const RGB in = fine.leafGather(static_cast<int>(e));
    // Push-pull identity at a leaf: L = Le + rho * (gathered irradiance / pi), exactly.
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(el[e].L[c], el[e].Le[c] + el[e].rho[c] * in[c], 1e-12);
    absorbed += (RGB(1.0) - el[e].rho) * in * (kPi * el[e].area);
    emitted += el[e].Le * (kPi * el[e].area);
  }
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(absorbed[c], emitted[c], 1e-2 * emitted[c]);

  // Stopping early: the total power is short by at most r * rho/(1-rho) (rho max 0.7).
  RadiosityOptions loose = o;
  loose.tolerance = 1e-3;
  RadiositySolver coarse(mesh, loose);
  coarse.solve();
  const double Pf = fine.stats().totalPower, Pc = coarse.stats().totalPower;
  // Different refinement (the coarse solution refines with less converged brightness) adds
  // a discretisation difference, of either sign (each hierarchy's leaves are closure-corrected
  // on their own); allow the closure error on top.
  EXPECT_NEAR(Pc, Pf, Pf * (1e-3 * 0.7 / 0.3 + 5e-3));
}

// Determinism: the same seed gives a bit-identical solution with 1 and 2 threads.
TEST(Radiosity, DeterministicAcrossThreadCounts) {
  Scene sc = uniformBox(0.5, 0.0);
  addQuad(sc, Vec3(0.3, 0.3, 0.5), Vec3(0.7, 0.3, 0.5), Vec3(0.7, 0.7, 0.5), Vec3(0.3, 0.7, 0.5), 0);
  sc.materials.push_back({"light", RGB(0.5), RGB(10.0)});
  sc.faces[3].material = 1;
  PatchMesh mesh = meshScene(sc);
  RadiosityOptions o = fastOptions();
  o.eps = 2e-4;
  o.threads = 1;
  RadiositySolver s1(mesh, o);
  s1.solve();
  o.threads = 2;
  RadiositySolver s2(mesh, o);
  s2.solve();
  ASSERT_EQ(s1.elements().size(), s2.elements().size());
  ASSERT_EQ(s1.links().size(), s2.links().size());
  for (size_t i = 0; i < s1.elements().size(); ++i)
    for (int c = 0; c < 3; ++c) ASSERT_EQ(s1.elements()[i].L[c], s2.elements()[i].L[c]);
  for (size_t i = 0; i < s1.links().size(); ++i) {
    ASSERT_EQ(s1.links()[i].F, s2.links()[i].F);
    ASSERT_EQ(s1.links()[i].vis, s2.links()[i].vis);
  }
  // A different seed changes the visibility estimates of partial links.
  o.seed = 99;
  RadiositySolver s3(mesh, o);
  s3.solve();
  bool differs = s3.links().size() != s1.links().size();
  for (size_t i = 0; !differs && i < s1.links().size(); ++i) differs = s1.links()[i].vis != s3.links()[i].vis;
  EXPECT_TRUE(differs);
}

// A scene without emitters is valid and solves to black.
TEST(Radiosity, NoEmitterSolvesToBlack) {
  PatchMesh mesh = meshScene(uniformBox(0.5, 0.0));
  RadiositySolver s(mesh, fastOptions());
  s.solve();
  EXPECT_FALSE(s.stats().hasEmitter);
  EXPECT_EQ(s.stats().emittedPower, 0.0);
  for (const auto& el : s.elements()) EXPECT_EQ(el.L.sum(), 0.0);
}

TEST(Radiosity, BadOptionsAreErrors) {
  PatchMesh mesh = meshScene(uniformBox(0.5, 1.0));
  RadiosityOptions o;
  o.eps = -1;
  EXPECT_THROW(RadiositySolver(mesh, o), Error);
  o = RadiosityOptions();
  o.eps = std::nan("");
  EXPECT_THROW(RadiositySolver(mesh, o), Error);
  o = RadiosityOptions();
  o.visRays = 0;
  EXPECT_THROW(RadiositySolver(mesh, o), Error);
}

// Refinement follows brightness: with a small light, the elements linked to it refine more
// deeply than the patch-level links of dark pairs, and a smaller eps gives more elements.
TEST(Radiosity, RefinementIsBrightnessWeighted) {
  Scene sc = uniformBox(0.5, 0.0);
  sc.materials.push_back({"light", RGB(0.5), RGB(0.0)});
  const Vec3 below(0.5, 0.0, 0.5);
  addQuad(sc, Vec3(0.4, 0.999, 0.4), Vec3(0.6, 0.999, 0.4), Vec3(0.6, 0.999, 0.6), Vec3(0.4, 0.999, 0.6), 1,
          &below);
  sc.materials[1].emission = RGB(50.0);
  PatchMesh mesh = meshScene(sc);
  RadiosityOptions o = fastOptions();
  o.eps = 1e-3;
  RadiositySolver a(mesh, o);
  a.solve();
  o.eps = 1e-4;
  RadiositySolver b(mesh, o);
  b.solve();
  EXPECT_GT(b.stats().elements, a.stats().elements);
  EXPECT_GT(b.stats().links, a.stats().links);
}

// Oracle::Error weighs a link by what its receiver reflects: a black floor under a small lamp
// is split by the BFA oracle (it receives the most) and never by Error (nothing it receives
// comes back), while the grey walls are refined by both. With the reflectance dropped from the
// Error estimate the floor is split as under BFA.
TEST(Radiosity, ErrorOracleRefinesOnlyWhatReflects) {
  Scene sc;
  const int grey = addMaterial(sc, RGB(0.5), RGB(0.0)), black = addMaterial(sc, RGB(0.0), RGB(0.0));
  const int mats[6] = {grey, grey, black, grey, grey, grey};  // y = 0, the floor, is black
  sc = closedBox(1.0, Vec3(0.0), mats, sc);
  const int light = addMaterial(sc, RGB(0.5), RGB(50.0));
  const Vec3 below(0.5, 0.0, 0.5);
  addQuad(sc, Vec3(0.4, 0.999, 0.4), Vec3(0.6, 0.999, 0.4), Vec3(0.6, 0.999, 0.6), Vec3(0.4, 0.999, 0.6), light,
          &below);
  PatchMesh mesh = meshScene(sc);
  auto split = [&](RadiosityOptions::Oracle oracle, bool floor) {
    RadiosityOptions o = fastOptions();
    o.eps = 1e-4;
    o.oracle = oracle;
    RadiositySolver s(mesh, o);
    s.solve();
    int n = 0;
    for (const Element& e : s.elements()) {
      const bool onFloor = mesh.materials.at(mesh.patches.at(size_t(e.patch)).material).reflectance.maxc() == 0;
      if (e.level > 0 && onFloor == floor) ++n;
    }
    return n;
  };
  EXPECT_GT(split(RadiosityOptions::Oracle::BFA, true), 0);
  EXPECT_EQ(split(RadiosityOptions::Oracle::Error, true), 0);
  EXPECT_GT(split(RadiosityOptions::Oracle::Error, false), 0);
}

// Hard geometry stays finite: a sliver emitter (aspect ratio 1e6) and a tiny patch (1e-6 of
// the box's size) inside a box. The solution has no NaN or Inf, is non-negative, and the
// energy balance identity at every leaf holds (L = Le + rho * gathered, to 1e-9 relative).
TEST(Radiosity, SliversAndTinyPatchesStayFinite) {
  Scene sc = uniformBox(0.5, 0.0);
  int light = addMaterial(sc, RGB(0.5), RGB(1e3), "sliver");
  const Vec3 down(0.5, 0.0, 0.5), up(0.5, 1.0, 0.5);
  // Sliver: 0.8 long, 8e-7 wide, facing down.
  int b = static_cast<int>(sc.vertices.size());
  sc.vertices.insert(sc.vertices.end(), {Vec3(0.1, 0.9, 0.5), Vec3(0.9, 0.9, 0.5), Vec3(0.5, 0.9, 0.5 + 8e-7)});
  sc.faces.push_back({{b, b + 1, b + 2}, light, 0});
  if (glm::dot(glm::cross(sc.vertices[b + 1] - sc.vertices[b], sc.vertices[b + 2] - sc.vertices[b]), down - sc.vertices[b]) < 0)
    std::swap(sc.faces.back().vertices[1], sc.faces.back().vertices[2]);
  // Tiny square on the floor, facing up.
  addQuad(sc, Vec3(0.3, 1e-7, 0.3), Vec3(0.3 + 1e-6, 1e-7, 0.3), Vec3(0.3 + 1e-6, 1e-7, 0.3 + 1e-6),
          Vec3(0.3, 1e-7, 0.3 + 1e-6), 0, &up);
  PatchMesh mesh = meshScene(sc);
  ASSERT_EQ(mesh.patches.size(), 8u);
  RadiositySolver s(mesh, fastOptions());
  s.solve();
  EXPECT_TRUE(s.stats().converged);
  const auto& el = s.elements();
  double total = 0;
  for (size_t e = 0; e < el.size(); ++e) {
    for (int c = 0; c < 3; ++c) {
      ASSERT_TRUE(std::isfinite(el[e].L[c])) << e;
      ASSERT_GE(el[e].L[c], 0.0) << e;
    }
    if (!el[e].isLeaf()) continue;
    for (bool emitters : {false, true}) {
      const double k = s.closureScale(static_cast<int>(e), emitters);
      ASSERT_TRUE(std::isfinite(k) && k > 0) << e;
    }
    const RGB in = s.leafGather(static_cast<int>(e));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(el[e].L[c], el[e].Le[c] + el[e].rho[c] * in[c], 1e-9 * (1 + el[e].L[c]));
    total += el[e].L.r * el[e].area;
  }
  EXPECT_GT(total, 0.0);  // the sliver's light reached the box
  for (const auto& l : s.links()) {
    ASSERT_TRUE(std::isfinite(l.F));
    ASSERT_GE(l.F, 0.0);
    ASSERT_LE(l.F, 1.0);
  }
}

// Reflectance near 1 (issue: a rho = 0.999 cube did not finish). The sweeps' changes shrink by
// q ~ rho per sweep, so a plain Jacobi solve needs ln(tol)/ln(rho) ~ 14,000 sweeps at rho =
// 0.999, and its last change (1e-5) would leave 1% of error. The solver estimates the error left
// from the decay (change / (1 - q)) and extrapolates the slowest mode (Aitken). In the furnace
// it must reach the exact solution of its discrete system (solved here directly, by Gaussian
// elimination) within the tolerance, in few sweeps. That solution is not quite E/(1-rho): the
// quadrature's closure error dC (sum of F over a patch's links minus 1, ~1e-6) moves it by
// rho dC / (1 - rho), which is 1% at rho = 0.999 with dC = 1e-5: ill-conditioning of the
// problem, not an error of the solver, and reported here.
// A solve whose receivers gather more than surrounds them (every wall of a rho = 0.8 furnace
// there twice, past the mesher, so that each receiver's form factors sum to 2 and a sweep
// multiplies the light by 1.6) must stop with an input error that names the cause, not run on
// to 1e13 or infinity. Without the check it returns NaN everywhere after 515 sweeps.
TEST(RadiosityStability, DivergingSolveStopsWithAnError) {
  PatchMesh mesh = meshScene(uniformBox(0.8, 1.0));
  const size_t n = mesh.patches.size();
  for (size_t i = 0; i < n; ++i) mesh.patches.push_back(mesh.patches[i]);
  RadiositySolver s(mesh, patchLevelOptions());
  try {
    s.solve();
    double worst = 0;
    for (const auto& el : s.elements()) worst = std::max(worst, el.L.maxc());
    FAIL() << "solved, with L up to " << worst << " after " << s.stats().iterations << " sweeps, " << s.stats().links << " links";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::Input);
    expectContains(e.what(), {"diverges", "summing to 2", "coincident"});
    if (getenv("RG_VERBOSE")) printf("%s\n", e.what());
  }
}

TEST(RadiosityStability, HighReflectanceFurnaceConverges) {
  for (double rho : {0.9, 0.99, 0.999}) {
    const double E = 1.0, exact = E / (1 - rho);
    MeshOptions mo;
    mo.maxEdge = 0.5;
    PatchMesh mesh = meshScene(uniformBox(rho, E), mo);
    RadiosityOptions o = patchLevelOptions();
    o.tolerance = 1e-6;
    o.maxIterations = 200;
    RadiositySolver s(mesh, o);
    s.solve();
    const auto& st = s.stats();
    if (getenv("RG_VERBOSE"))
      printf("rho %.3f: %d sweeps, %d extrapolations, error estimate %.2e, L %.9g (exact %.9g)\n", rho,
             st.iterations, st.extrapolations, st.errorEstimate, s.elements()[0].L.r, exact);
    ASSERT_TRUE(st.converged) << rho;
    EXPECT_LT(st.iterations, 60) << rho;
    EXPECT_LT(st.errorEstimate, o.tolerance);
    // The discrete system L_i - rho sum_l T_l L_source(l) = E over the patches (patch-level links).
    const int n = st.patches;
    ASSERT_EQ(st.elements, n);
    std::vector<std::vector<double>> A(n, std::vector<double>(n + 1, 0.0));
    double maxClosureError = 0;
    for (int i = 0; i < n; ++i) {
      A[i][i] = 1;
      A[i][n] = E;
      auto [b, end] = s.linksOf(i);
      for (auto* l = b; l != end; ++l) A[i][l->source] -= rho * l->transport();
      maxClosureError = std::max(maxClosureError, std::abs(closure(s, i) - 1));
    }
    for (int c = 0; c < n; ++c)  // Gaussian elimination (diagonally dominant: no pivoting needed)
      for (int r = 0; r < n; ++r)
        if (r != c) {
          const double f = A[r][c] / A[c][c];
          for (int k = c; k <= n; ++k) A[r][k] -= f * A[c][k];
        }
    double worst = 0, worstAnalytic = 0;
    for (int i = 0; i < n; ++i) {
      const double direct = A[i][n] / A[i][i];
      worst = std::max(worst, std::abs(s.elements()[i].L.r - direct) / direct);
      worstAnalytic = std::max(worstAnalytic, std::abs(s.elements()[i].L.r - exact) / exact);
    }
    if (getenv("RG_VERBOSE"))
      printf("    vs the direct solve %.2e, vs E/(1-rho) %.2e (closure error %.1e)\n", worst, worstAnalytic,
             maxClosureError);
    // the estimate is for the total power; allow 10x for the element-wise worst case
    EXPECT_LT(worst, 10 * o.tolerance) << rho;
    // and the analytic value within the closure error's amplification (with 2x margin)
    EXPECT_LT(worstAnalytic, 2 * rho * maxClosureError / (1 - rho) + 10 * o.tolerance) << rho;
  }
}

// The gather finds the leaf under every camera and hemisphere hit with locateLeaf, which reads
// the patch's parameters of the point and descends the quadtree without geometry. Every leaf of
// a refined scene with triangles, parallelograms and skewed quads must be found again from
// points inside it, from its patch and from each ancestor (a swapped quarter or a wrong
// triangle order fails here, and so does a descent that stops early).
TEST(Radiosity, LocateLeafFindsTheLeafHoldingAPoint) {
  Scene s;
  const int white = addMaterial(s, RGB(0.7), RGB(0.0));
  const int lamp = addMaterial(s, RGB(0.0), RGB(20.0));
  const Vec3 inside(0.5, 0.5, 0.5);
  // A closed box whose floor is a skewed (non-parallelogram) quad and whose back wall is two
  // triangles, with a lamp under the ceiling.
  addQuad(s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1.1, 0, 1.05), Vec3(-0.05, 0, 0.9), white, &inside);
  addQuad(s, Vec3(0, 1, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(0, 1, 1), white, &inside);
  addQuad(s, Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(-0.05, 1, 1), Vec3(-0.05, 0, 0.9), white, &inside);
  addQuad(s, Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(1, 1, 1), Vec3(1.1, 0, 1.05), white, &inside);
  addQuad(s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), white, &inside);
  {
    const int base = static_cast<int>(s.vertices.size());
    s.vertices.insert(s.vertices.end(), {Vec3(-0.05, 0, 0.9), Vec3(1.1, 0, 1.05), Vec3(1, 1, 1), Vec3(0, 1, 1)});
    Vec3 a = s.vertices[size_t(base)], b = s.vertices[size_t(base) + 1], c = s.vertices[size_t(base) + 2];
    const bool flip = glm::dot(glm::cross(b - a, c - a), inside - a) < 0;
    s.faces.push_back({flip ? std::vector<int>{base, base + 2, base + 1} : std::vector<int>{base, base + 1, base + 2}, white, 0});
    a = s.vertices[size_t(base)]; b = s.vertices[size_t(base) + 2]; c = s.vertices[size_t(base) + 3];
    const bool flip2 = glm::dot(glm::cross(b - a, c - a), inside - a) < 0;
    s.faces.push_back({flip2 ? std::vector<int>{base, base + 3, base + 2} : std::vector<int>{base, base + 2, base + 3}, white, 0});
  }
  addQuad(s, Vec3(0.4, 0.99, 0.4), Vec3(0.6, 0.99, 0.4), Vec3(0.6, 0.99, 0.6), Vec3(0.4, 0.99, 0.6), lamp, &inside);
  MeshOptions mo;
  mo.contactGap = 0;
  PatchMesh mesh = meshScene(s, mo);
  RadiosityOptions o = fastOptions();
  o.eps = 2e-5;
  RadiositySolver solver(mesh, o);
  solver.solve();
  const RadiositySolution& sol = solver.solution();
  const auto& el = sol.elements();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int checked = 0, triangles = 0, deepest = 0;
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf() || el[i].level == 0) continue;
    const Polygon& q = el[i].poly;
    const Vec3 centre = q.centroid();
    for (int k = 0; k < 4; ++k) {
      // Well inside the leaf: a uniform point pulled halfway to the centroid.
      const Vec3 y = 0.5 * (q.sampleUniform(U(rng), U(rng)) + centre);
      for (int a = int(i); a >= 0; a = el[size_t(a)].parent)
        ASSERT_EQ(sol.locateLeaf(a, y), int(i)) << "leaf " << i << " (level " << el[i].level << ", "
                                                << q.n << " vertices) from element " << a;
    }
    ++checked;
    triangles += q.n == 3;
    deepest = std::max(deepest, el[i].level);
  }
  // The scene must have exercised both descents, deep enough to matter.
  EXPECT_GT(triangles, 50);
  EXPECT_GT(checked - triangles, 200);
  EXPECT_GE(deepest, 4);
}

// A gap the solver's rays missed. A unit lamp (Le = 1) lights a unit receiver (rho = 0.5) 2
// above it through a 0.1 x 0.1 hole in a black plate halfway between them: the patch pair's
// 16 rays see about 1.5% of it visible and are all blocked (for 7 of seeds 1-8). Nothing else
// reflects, so the receiver's mean radiance is rho / (pi A_r) times the integral over both
// squares of V cos cos / r^2, which a segment passes exactly when its midpoint lies in the hole:
// estimated here from 2^20 stratified pairs (standard error 0.5%). Off, the blocked link is
// never refined and the receiver stays below 40% of it (0 on 7 seeds, 35% on seed 3). On, the
// link is refined by its bound and the sub-pairs' own rays find the hole: measured 77-87% at
// the default eps, what is left being sub-pairs whose bound fell below eps before their rays
// found it (the same one-sided loss, smaller), and 92-94% at eps 1e-5. So: at least 70% at the
// default, within 10% at 1e-5.
TEST(Radiosity, AGapTheRaysMissedStillPassesLight) {
  Scene sc;
  const int lamp = addMaterial(sc, RGB(0.0), RGB(1.0), "lamp");
  const int recv = addMaterial(sc, RGB(0.5), RGB(0.0), "receiver");
  const int black = addMaterial(sc, RGB(0.0), RGB(0.0), "plate");
  const Vec3 up(0.5, 5.0, 0.5), down(0.5, -5.0, 0.5);
  addQuad(sc, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 1), Vec3(0, 0, 1), lamp, &up);
  addQuad(sc, Vec3(0, 2, 0), Vec3(1, 2, 0), Vec3(1, 2, 1), Vec3(0, 2, 1), recv, &down);
  const double h0 = 0.45, h1 = 0.55;  // the hole, in x and z
  auto plate = [&](double x0, double x1, double z0, double z1) {
    addQuad(sc, Vec3(x0, 1, z0), Vec3(x1, 1, z0), Vec3(x1, 1, z1), Vec3(x0, 1, z1), black, &down);
  };
  plate(-1, 2, -1, h0);
  plate(-1, 2, h1, 2);
  plate(-1, h0, h0, h1);
  plate(h1, 2, h0, h1);
  const int k = 1 << 10;  // 2^10 x 2^10 pairs, stratified on the receiver
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> U(0, 1);
  double sum = 0, sum2 = 0;
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < k; ++j) {
      const Vec3 x(U(rng), 0, U(rng)), y((i + U(rng)) / k, 2, (j + U(rng)) / k);
      const Vec3 m = 0.5 * (x + y);
      double g = 0;
      if (m.x > h0 && m.x < h1 && m.z > h0 && m.z < h1) {
        const Vec3 d = y - x;
        const double r2 = glm::dot(d, d);
        g = (d.y * d.y / r2) / r2;  // cos at both ends (both normals along y) over r^2
      }
      sum += g;
      sum2 += g * g;
    }
  const double n = double(k) * k, mean = sum / n, se = std::sqrt((sum2 / n - mean * mean) / n);
  const double expect = 0.5 / kPi * mean;
  ASSERT_LT(se, 0.01 * mean);
  auto received = [&](RadiosityOptions::RefineOccluded ro, uint64_t seed, double eps) {
    MeshOptions mo;
    mo.maxEdge = 0;  // the lamp and the receiver are one patch each
    PatchMesh mesh = meshScene(sc, mo);
    RadiosityOptions o;
    o.refineOccluded = ro;
    o.seed = seed;
    o.eps = eps;
    RadiositySolver s(mesh, o);
    s.solve();
    double p = 0, a = 0;
    for (const auto& e : s.elements())
      if (e.isLeaf() && s.solution().patchSourceFace(e.patch) == 1) {  // the receiver, face 1
        p += e.L.r * e.area;
        a += e.area;
      }
    return p / a / expect;
  };
  using R = RadiosityOptions::RefineOccluded;
  const double eps = RadiosityOptions().eps;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    EXPECT_LT(received(R::Off, seed, eps), 0.4) << "seed " << seed;
    const double on = received(R::On, seed, eps);
    EXPECT_GT(on, 0.7) << "seed " << seed;
    EXPECT_LT(on, 1.02) << "seed " << seed;
    EXPECT_NEAR(received(R::On, seed, 1e-5), 1.0, 0.1) << "seed " << seed;
  }
}

// RadiosityOptions::refineStop ends the refinement once a pass splits fewer than that fraction
// of the links. A box with a small lamp and a block under it, eps 1e-4, where the passes after
// the first split 2% and then under 0.1% of the links. Stopped by the default 1e-3, the solve
// goes without under 1% of the links of one refined until nothing splits (the first pass it
// skips would split under 0.1%, each split makes four links of one, and later passes split less
// again), and what it leaves unsplit moves the patches' radiance (area-weighted L1 of channels)
// by at most a quarter of what a quarter of the eps moves it by. Stopping after the first pass
// (refineStop 0.5) goes without 2.3% of the links and fails the first bound.
TEST(Radiosity, RefinementStopsWhenAPassSplitsAlmostNothing) {
  Scene sc = uniformBox(0.6, 0.0);
  const int grey = addMaterial(sc, RGB(0.6), RGB(0.0));
  addBox(sc, Vec3(0.3, 0.0, 0.3), Vec3(0.55, 0.4, 0.55), grey);
  const int light = addMaterial(sc, RGB(0.5), RGB(50.0));
  const Vec3 below(0.5, 0.0, 0.5);
  addQuad(sc, Vec3(0.4, 0.999, 0.4), Vec3(0.6, 0.999, 0.4), Vec3(0.6, 0.999, 0.6), Vec3(0.4, 0.999, 0.6), light,
          &below);
  PatchMesh mesh = meshScene(sc);
  auto solve = [&](double eps, double stop) {
    RadiosityOptions o = fastOptions();
    o.tolerance = 1e-9;
    o.eps = eps;
    o.refineStop = stop;
    auto s = std::make_unique<RadiositySolver>(mesh, o);
    s->solve();
    return s;
  };
  auto diff = [&](const RadiositySolver& a, const RadiositySolver& b) {
    double d = 0, n = 0;
    for (int p = 0; p < a.stats().patches; ++p) {
      const Element& x = a.elements()[size_t(p)];
      const Element& y = b.elements()[size_t(p)];
      d += x.area * (std::abs(x.L.r - y.L.r) + std::abs(x.L.g - y.L.g) + std::abs(x.L.b - y.L.b));
      n += x.area * y.L.sum();
    }
    return d / n;
  };
  const auto full = solve(1e-4, 0.0), stopped = solve(1e-4, 1e-3), early = solve(1e-4, 0.5), finer = solve(2.5e-5, 0.0);
  const double scale = diff(*full, *finer);
  std::printf("passes: full %d, stopped %d, early %d; links %d / %d / %d; moved by eps/4 %.3g%%, by the stop "
              "%.3g%%, by stopping early %.3g%%\n",
              full->stats().refinePasses, stopped->stats().refinePasses, early->stats().refinePasses,
              full->stats().links, stopped->stats().links, early->stats().links, 100 * scale,
              100 * diff(*stopped, *full), 100 * diff(*early, *full));
  EXPECT_GT(full->stats().refinePasses, 2);
  EXPECT_LT(stopped->stats().refinePasses, full->stats().refinePasses);
  EXPECT_GE(stopped->stats().links, 0.99 * full->stats().links);
  EXPECT_LT(early->stats().links, 0.99 * full->stats().links);  // the bound catches a stop that comes too soon
  EXPECT_LE(diff(*stopped, *full), 0.25 * scale);
}
