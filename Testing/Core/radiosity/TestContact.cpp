// Surfaces in contact and nearly so (issue 10): the solution and the gather at a crease, where
// cos cos / r^2 is singular along the shared edge, and a closed room holding a box 1e-4 thick and
// two plates 1e-4 apart.
#include "gather/Gather.h"
#include "geometry/FormFactor.h"
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"
#include "TestScenes.h"
#include <gtest/gtest.h>
#include <cmath>
#include <cstdio>
#include <cstdlib>

using namespace rg;
using namespace rgtest;

namespace {

// The open crease: a unit floor A (y = 0, reflectance 0.5, no emission) and a unit wall B
// (x = 0, emitting Le = 1, reflectance 0), sharing the edge x = y = 0. Nothing else, so the
// floor's radiance is exactly 0.5 F(x -> B) at each point, and B's is 1.
Scene crease() {
  Scene s;
  const int floorMat = addMaterial(s, RGB(0.5), RGB(0.0), "floor");
  const int wallMat = addMaterial(s, RGB(0.0), RGB(1.0), "wall");
  const Vec3 up(0.5, 1, 0.5), right(1, 0.5, 0.5);
  addQuad(s, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 0, 1), Vec3(0, 0, 1), floorMat, &up);
  addQuad(s, Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3(0, 1, 1), Vec3(0, 0, 1), wallMat, &right);
  return s;
}

// F(receiver -> source) to ~1e-9: the receiver cut into 8 x 8 pieces, each with the 8-point
// rule, of the analytic point form factor (smooth but for a d log d term at the shared edge).
double accurateFormFactor(const Polygon& r, const Polygon& s) {
  if (r.n != 4) return std::nan("");  // floor leaves are quads (the floor is a square)
  double sum = 0;
  const int K = 8;
  for (int i = 0; i < K; ++i)
    for (int j = 0; j < K; ++j) {
      auto P = [&](double u, double v) {
        return (1 - u) * (1 - v) * r.v[0] + u * (1 - v) * r.v[1] + u * v * r.v[2] + (1 - u) * v * r.v[3];
      };
      const double u0 = double(i) / K, u1 = (i + 1.0) / K, v0 = double(j) / K, v1 = (j + 1.0) / K;
      Polygon piece = r;
      piece.v[0] = P(u0, v0);
      piece.v[1] = P(u1, v0);
      piece.v[2] = P(u1, v1);
      piece.v[3] = P(u0, v1);
      sum += piece.area() * formFactorPolygonPolygon(piece, s, 8);
    }
  return sum / r.area();
}
}  // namespace

// The solution at the crease. With the closure correction, a floor leaf gathers exactly its own
// quadrature of F(leaf -> B), patch by patch of B (order 3, or 6 for B's patches near the leaf,
// or the leaf's lower tier where all of B is far: ReceiverFormFactors; B's radiance is its
// emission, 1): L = 0.5 F_q(leaf -> B), to rounding. That
// quadrature's error next to the shared edge (where the point form factor has a d log d term)
// must stay within the 1e-2 column-closure defect stated in TestLights.cpp; it is computed here
// against an 8 x 8 x order-8 rule for every leaf.
TEST(RadiosityStability, CreaseLeavesAreTheirQuadratureOfTheExactFormFactor) {
  MeshOptions mo;
  mo.maxEdge = 0.25;
  const PatchMesh mesh = meshScene(crease(), mo);
  RadiosityOptions o;
  o.eps = 1e-4;  // refines towards the crease
  o.tolerance = 1e-10;
  RadiositySolver s(mesh, o);
  s.solve();
  ASSERT_TRUE(s.stats().converged);
  ASSERT_GE(s.stats().maxLevel, 2);
  Polygon wall;  // B in one piece: the union of its patches
  wall.n = 4;
  wall.v[0] = Vec3(0, 0, 0);
  wall.v[1] = Vec3(0, 1, 0);
  wall.v[2] = Vec3(0, 1, 1);
  wall.v[3] = Vec3(0, 0, 1);
  int checked = 0, atEdge = 0;
  double worstQuad = 0;
  for (const Element& e : s.elements()) {
    if (!e.isLeaf()) continue;
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(e.L[c]) && e.L[c] >= 0);
    if (e.Le.r > 0) {
      EXPECT_NEAR(e.L.r, 1.0, 1e-12);
      continue;
    }
    // The leaf's own rule for each of B's patches (a higher order for the near ones; for the
    // others the leaf's one tier, from the nearest of them).
    const ReceiverFormFactors ff(e.poly, o.quadOrder);
    double nearest = HUGE_VAL;
    for (const Patch& p : mesh.patches)
      if (mesh.materials[size_t(p.material)].emission.r > 0 && ff.ratio(p.poly) >= ReceiverFormFactors::kNearRatio)
        nearest = std::min(nearest, ff.ratio(p.poly));
    const auto tier = ReceiverFormFactors::tierFor(nearest);
    double f3 = 0;
    for (const Patch& p : mesh.patches)
      if (mesh.materials[size_t(p.material)].emission.r > 0) f3 += ff.to(p.poly, ff.ratio(p.poly), tier);
    const double exact = accurateFormFactor(e.poly, wall);
    EXPECT_NEAR(e.L.r, 0.5 * f3, 1e-9 * std::max(1.0, f3)) << "leaf at " << e.poly.centroid().x;
    const double q = std::abs(f3 / exact - 1);
    worstQuad = std::max(worstQuad, q);
    EXPECT_LT(q, 1e-2) << "quadrature error at x = " << e.poly.centroid().x;
    ++checked;
    double xmin = 1;
    for (int k = 0; k < e.poly.n; ++k) xmin = std::min(xmin, e.poly.v[k].x);
    atEdge += xmin == 0.0;
  }
  EXPECT_GE(checked, 16);
  EXPECT_GE(atEdge, 4);  // leaves touching the crease were checked
  if (getenv("RG_VERBOSE"))
    printf("%d floor leaves (%d at the crease), worst quadrature error %.2e\n", checked, atEdge, worstQuad);
}

// The gather at the crease: at 1e-6, 1e-3 and 0.1 from the shared edge, every estimator's
// irradiance sample mean agrees with pi F(x -> B), analytic (Lambert's contour formula; B's
// radiance is exactly 1), within 5 of its standard errors. Method A is left out: its variance is
// infinite next to a shared edge (issue 9), so its standard error means nothing there.
TEST(GatherStability, CreaseGatherIsUnbiased) {
  MeshOptions mo;
  mo.maxEdge = 0.25;
  const PatchMesh mesh = meshScene(crease(), mo);
  RadiosityOptions ro;
  ro.eps = 1e-4;
  RadiositySolver s(mesh, ro);
  s.solve();
  Polygon wall;
  wall.n = 4;
  wall.v[0] = Vec3(0, 0, 0);
  wall.v[1] = Vec3(0, 1, 0);
  wall.v[2] = Vec3(0, 1, 1);
  wall.v[3] = Vec3(0, 0, 1);
  struct Cfg { const char* e; Method m; int M; };
  const Cfg cfgs[] = {{"hemisphere", Method::B, 200000}, {"nee", Method::B, 100000}, {"links", Method::B, 100000},
                      {"links", Method::C, 100000},      {"links", Method::D, 100000}, {"mis", Method::B, 100000},
                      {"formfactors", Method::D, 1000}};
  int floorPatch = -1;
  for (size_t i = 0; i < mesh.patches.size(); ++i)
    if (mesh.patches[i].normal.y > 0.5 && glm::length(mesh.patches[i].poly.centroid() - Vec3(0.125, 0, 0.125)) < 1e-9)
      floorPatch = int(i);
  ASSERT_GE(floorPatch, 0);
  for (double d : {1e-6, 1e-3, 0.1}) {
    const Vec3 x(d, 0.0, 0.1);  // in the floor patch at the crease, near z = 0.125
    const double exact = kPi * formFactorPointPolygon(x, Vec3(0, 1, 0), wall);
    ASSERT_GT(exact, 0.1);
    for (const Cfg& c : cfgs) {
      GatherOptions o;
      o.estimator = c.e;
      o.method = c.m;
      Gatherer g(s, o);
      const int leaf = g.locateLeaf(floorPatch, x);
      ASSERT_GE(leaf, 0);
      Rng rng(91, 3);
      RayCounts rays;
      const GatherPoint p{x, Vec3(0, 1, 0), leaf};
      double sum = 0, sum2 = 0;
      for (int i = 0; i < c.M; ++i) {
        SampleContext sc(rng, rays);
        sc.u[0] = rng.uniform();
        sc.u[1] = rng.uniform();
        const double v = g.irradiance(p, sc).r;
        ASSERT_TRUE(std::isfinite(v) && v >= 0) << c.e;
        sum += v;
        sum2 += v * v;
      }
      const double mean = sum / c.M, se = std::sqrt(std::max(0.0, sum2 / c.M - mean * mean) / c.M);
      if (getenv("RG_VERBOSE"))
        printf("d %.0e %-11s %s: %.6f +- %.6f, exact %.6f\n", d, c.e, methodName(c.m), mean, se, exact);
      EXPECT_NEAR(mean, exact, 5 * se + 1e-9 * exact) << c.e << " " << methodName(c.m) << " at d = " << d;
    }
  }
}

// The furnace with near-coincident surfaces (rgtest::nearCoincidentBox: a slab 1e-4 thick and
// two plates 1e-4 apart in a closed box, everything of reflectance 0.5 and emission 1): the
// exact radiance is 2 everywhere, also inside the gap, whose faces see each other with a form
// factor of nearly 1 and the room only through the 1e-4 slits.
//  - The solution: every leaf finite and non-negative; the power balance total = emitted /
//    (1 - rho) within rho / (1 - rho) times the 1e-2 column-closure defect of order-3 quadrature
//    (as in TestLights.cpp).
//  - The gather at points in the gap, on the slab and next to it: I / pi is an average of the
//    solution's radiance over the points that the hemisphere sees, so it must lie within the
//    range of the leaves' radiance, up to 5 standard errors. A ray leaking out of the gap or
//    into a solid would find nothing (0) or the wrong side, and fall below that range.
TEST(RadiosityStability, NearCoincidentSurfacesInAFurnace) {
  const double rho = 0.5, E = 1.0;
  const PatchMesh mesh = meshScene(nearCoincidentBox(rho, E));
  RadiosityOptions o;
  o.tolerance = 1e-8;
  RadiositySolver s(mesh, o);
  s.solve();
  ASSERT_TRUE(s.stats().converged);
  double lo = HUGE_VAL, hi = 0, sumA = 0, sumAL = 0;
  for (const Element& e : s.elements()) {
    if (!e.isLeaf()) continue;
    for (int c = 0; c < 3; ++c) ASSERT_TRUE(std::isfinite(e.L[c]) && e.L[c] >= 0);
    lo = std::min(lo, e.L.r);
    hi = std::max(hi, e.L.r);
    sumA += e.area;
    sumAL += e.area * e.L.r;
  }
  const double exact = E / (1 - rho);
  EXPECT_NEAR(s.stats().totalPower, s.stats().emittedPower / (1 - rho), rho / (1 - rho) * 1e-2 * s.stats().emittedPower / (1 - rho));
  EXPECT_NEAR(sumAL / sumA, exact, rho / (1 - rho) * 1e-2 * exact);
  if (getenv("RG_VERBOSE"))
    printf("%d leaves, %d links (%d partial), leaf radiance %.5f..%.5f, area mean %.6f, total/exact %.6f\n",
           s.stats().leaves, s.stats().links, s.stats().linksPartial, lo, hi, sumAL / sumA,
           s.stats().totalPower * (1 - rho) / s.stats().emittedPower);
  // The link estimator (with B, C or D) is left out at the point where four elements of the
  // facing plate meet: there each of them carries a quarter of I, but three are linked to
  // receivers beside x whose area-averaged form factor across the gap is ~1e-5, so the link table
  // chooses them with probability 1e-6..1e-8. The estimator stays unbiased but its tail is
  // unobservable in any sample: measured 0.50 +- 0.005 in 40,000 samples, against 2 (issue 9:
  // the link choice by area-averaged F). Method A is left out everywhere (infinite variance at
  // 1e-4 from a source).
  struct At { Vec3 x, n; const char* what; bool links; };
  const At points[] = {{Vec3(0.63, 0.25, 0.41), Vec3(0, 1, 0), "gap, lower face", true},
                       {Vec3(0.7, 0.25, 0.5), Vec3(0, 1, 0), "gap, lower face, where 4 elements meet", false},
                       {Vec3(0.56, 0.2501, 0.79), Vec3(0, -1, 0), "gap, upper face, at a corner of the slit", true},
                       {Vec3(0.3, 0.3001, 0.5), Vec3(0, 1, 0), "slab top", true},
                       {Vec3(0.3, 0.3, 0.21), Vec3(0, -1, 0), "slab bottom", true},
                       {Vec3(0.5, 0.0, 0.5), Vec3(0, 1, 0), "floor between them", true}};
  // With the choice resampled by point contribution (linkCandidates 8), the links estimator
  // finds those quarter-faces at every point.
  struct Est { const char* e; Method m; int candidates; };
  const Est ests[] = {{"nee", Method::B, 0},   {"hemisphere", Method::B, 0}, {"formfactors", Method::D, 0},
                      {"mis", Method::B, 0},   {"links", Method::B, 0},      {"links", Method::C, 0},
                      {"links", Method::D, 0}, {"links", Method::B, 8},      {"links", Method::D, 8}};
  for (const Est& es : ests) {
    const char* est = es.e;
    GatherOptions go;
    go.estimator = est;
    go.method = es.m;
    go.linkCandidates = es.candidates;
    Gatherer g(s, go);
    for (const At& a : points) {
      if (!a.links && std::string(est) == "links" && es.candidates == 0) continue;
      int patch = -1;
      for (size_t i = 0; i < mesh.patches.size() && patch < 0; ++i) {
        const Patch& p = mesh.patches[i];
        if (glm::dot(p.normal, a.n) > 0.99 && std::abs(glm::dot(a.x - p.poly.v[0], p.normal)) < 1e-12 &&
            g.locateLeaf(int(i), a.x) >= 0)
          patch = int(i);
      }
      ASSERT_GE(patch, 0) << a.what;
      const GatherPoint p{a.x, a.n, g.locateLeaf(patch, a.x)};
      Rng rng(17, 5);
      RayCounts rays;
      const int M = std::string(est) == "formfactors" ? 1000 : 40000;  // formfactors sums every link
      double sum = 0, sum2 = 0;
      for (int i = 0; i < M; ++i) {
        SampleContext sc(rng, rays);
        sc.u[0] = rng.uniform();
        sc.u[1] = rng.uniform();
        const double v = g.irradiance(p, sc).r / kPi;
        ASSERT_TRUE(std::isfinite(v) && v >= 0) << est << " " << a.what;
        sum += v;
        sum2 += v * v;
      }
      const double mean = sum / M, se = std::sqrt(std::max(0.0, sum2 / M - mean * mean) / M);
      if (getenv("RG_VERBOSE"))
        printf("%-11s %s M=%d %-42s I/pi %.5f +- %.5f\n", est, methodName(es.m), es.candidates, a.what, mean, se);
      EXPECT_GE(mean, lo - 5 * se) << est << " " << methodName(es.m) << " " << a.what;
      EXPECT_LE(mean, hi + 5 * se) << est << " " << methodName(es.m) << " " << a.what;
    }
  }
}

// An object resting on a floor, in a furnace (reflectance 0.5, Le = 1 everywhere: exact
// radiance 2 on every surface the room can see). The floor under the object sees only the
// object's back faces, so its radiance is its emission, 1. A floor element that straddles the
// footprint averages the two; the final gather reads that average next to the object (the
// Cornell box's floor beside its blocks was 7-10% too dark against Mitsuba). With the footprint
// cut into the floor (MeshOptions::contactGap) every floor leaf outside it stays within the
// furnace's own spread (sampled visibility: 1.903..2.100 in NearCoincidentSurfacesInAFurnace);
// without, leaves along the footprint fall far below it.
TEST(RadiosityStability, AnObjectRestingOnTheFloorDoesNotDimIt) {
  auto run = [](double gap, double& lo, double& mean) {
    Scene s = uniformBox(0.5, 1.0);  // face 2 is the floor, y = 0
    const size_t first = s.faces.size();
    addBox(s, Vec3(0.3, 0.0, 0.35), Vec3(0.6, 0.4, 0.55), 0);
    s.faces.erase(s.faces.begin() + long(first) + 2);  // open at the bottom, as the Cornell box's blocks
    MeshOptions mo;
    mo.contactGap = gap;
    const PatchMesh mesh = meshScene(s, mo);
    RadiosityOptions o;
    o.tolerance = 1e-8;
    RadiositySolver solver(mesh, o);
    solver.solve();
    ASSERT_TRUE(solver.stats().converged);
    lo = HUGE_VAL;
    double sumA = 0, sumAL = 0;
    for (const Element& e : solver.elements()) {
      if (!e.isLeaf() || mesh.patches[size_t(e.patch)].sourceFace != 2) continue;
      const Vec3 c = e.poly.centroid();
      if (c.x > 0.3 && c.x < 0.6 && c.z > 0.35 && c.z < 0.55) continue;  // under the object
      ASSERT_TRUE(std::isfinite(e.L.r) && e.L.r >= 0);
      lo = std::min(lo, e.L.r);
      sumA += e.area;
      sumAL += e.area * e.L.r;
    }
    mean = sumAL / sumA;
    if (getenv("RG_VERBOSE"))
      printf("contact gap %g: %d patches, %d leaves; floor leaves outside the footprint %.4f..., area mean %.5f\n",
             gap, mesh.report.patches, solver.stats().leaves, lo, mean);
  };
  double lo = 0, mean = 0;
  run(1e-3, lo, mean);
  // Leaves at a crease spread by the solver's sampled visibility, +-5% in a furnace (1.903..2.100
  // in NearCoincidentSurfacesInAFurnace); a leaf straddling the footprint averages 1 and 2.
  EXPECT_GE(lo, 1.85);
  // The area mean outside the footprint is the furnace's exact 2, within the balance tolerance
  // of the solver (1e-2 rho / (1 - rho), as in NearCoincidentSurfacesInAFurnace).
  const double tol = 1e-2 * 0.5 / (1 - 0.5) * 2.0;
  EXPECT_NEAR(mean, 2.0, tol);
  double loOff = 0, meanOff = 0;
  run(0.0, loOff, meanOff);
  EXPECT_LT(loOff, 1.85);
  EXPECT_GT(std::abs(meanOff - 2.0), tol);  // the fault this guards against, shown
}
