// Tests of rg::loadMgf: the hand-written corpus in Testing/Data/mgf (includes, transforms, every
// primitive, colours, materials), the errors (each message checked for file, line and include
// chain) and the dispatch by loadScene. Expected values are analytic; the tolerances say why.
#include "scene/Meshing.h"
#include "scene/Scene.h"
#include "Error.h"
#include "TestScenes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <map>
#include <string>
#include <vector>

#ifndef RG_TEST_DATA_DIR
#error "RG_TEST_DATA_DIR must be defined to the absolute path of Testing/Data"
#endif

namespace {

using rg::RGB;
using rg::Vec3;

const std::string kDir = std::string(RG_TEST_DATA_DIR) + "/mgf";
constexpr double kPi = rg::kPi;
/// Rounding of a few double operations on numbers of order 1 to 100.
constexpr double kRound = 1e-12;

struct TempDir : rgtest::ScopedTempDir {
  TempDir() : ScopedTempDir("radgather-mgf") {}
};

std::string loadError(const std::string& path) {
  return rgtest::loadErrorOf([](const std::string& p) { rg::loadMgf(p); }, path, "loadMgf");
}

using rgtest::expectContains;

std::vector<Vec3> points(const rg::Scene& s, const rg::Face& f) {
  std::vector<Vec3> p;
  for (int i : f.vertices) p.push_back(s.vertices[i]);
  return p;
}

/// Newell normal: its length is twice the area of a planar polygon.
Vec3 newell(const std::vector<Vec3>& p) {
  Vec3 n(0.0);
  for (size_t i = 0; i < p.size(); ++i) n += glm::cross(p[i], p[(i + 1) % p.size()]);
  return n;
}

Vec3 centroid(const std::vector<Vec3>& p) {
  Vec3 c(0.0);
  for (const auto& v : p) c += v;
  return c / double(p.size());
}

void expectVec(const Vec3& got, const Vec3& want, double tol, const std::string& what) {
  EXPECT_NEAR(got.x, want.x, tol) << what;
  EXPECT_NEAR(got.y, want.y, tol) << what;
  EXPECT_NEAR(got.z, want.z, tol) << what;
}

void expectRgb(const RGB& got, const RGB& want, double tol, const std::string& what) {
  EXPECT_NEAR(got.r, want.r, tol) << what;
  EXPECT_NEAR(got.g, want.g, tol) << what;
  EXPECT_NEAR(got.b, want.b, tol) << what;
}

/// Faces grouped by the name of their material.
std::map<std::string, std::vector<const rg::Face*>> byMaterial(const rg::Scene& s) {
  std::map<std::string, std::vector<const rg::Face*>> m;
  for (const auto& f : s.faces) m[s.materials[f.material].name].push_back(&f);
  return m;
}

// The Rec. 709 primaries with the equal-energy white point, derived independently of the reader
// (exact rational arithmetic, rounded to double): RGB -> XYZ, and the luminance of the red
// primary, the Y of RGB (1, 0, 0).
const double kRgbToXyz[3][3] = {{0.4969210174029451, 0.3390896921017403, 0.1639892904953146},
                                {0.25622489959839356, 0.6781793842034806, 0.06559571619812583},
                                {0.023293172690763052, 0.11302989736724676, 0.8636769299419902}};
constexpr double kRedLuminance = 0.25622489959839356;

Vec3 xyzOf(const RGB& c) {
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = kRgbToXyz[i][0] * c.r + kRgbToXyz[i][1] * c.g + kRgbToXyz[i][2] * c.b;
  return v;
}

// ---------------------------------------------------------------------------------------
// Includes and transforms

TEST(MgfIncludes, TransformOnIncludeLineAndNestedRelativePaths) {
  const std::string path = kDir + "/include_top.mgf";
  const rg::Scene s = rg::loadMgf(path);
  EXPECT_EQ(s.source, path);
  EXPECT_FALSE(s.camera.has_value());
  // Top triangle, then tri.mgf (its triangle and nested.mgf's half-size one) twice.
  ASSERT_EQ(s.faces.size(), 5u);
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "white");
  expectRgb(s.materials[0].reflectance, RGB(0.5), kRound, "rd 0.5 in the default colour");

  const Vec3 want[5][3] = {
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}},
      // "-t 10 0 0 -rz 90": translated first, then turned about z: (x, y) -> (-(y), x + 10)
      {{0, 10, 0}, {0, 12, 0}, {-2, 10, 0}},
      {{0, 10, 0}, {0, 11, 0}, {-1, 10, 0}},  // nested.mgf: scaled by 0.5 before that
      {{0, 0, 5}, {2, 0, 5}, {0, 2, 5}},      // inside "xf -t 0 0 5"
      {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}},
  };
  const int lines[5] = {11, 12, 12, 14, 14};  // faces of included files: the include's line
  for (int i = 0; i < 5; ++i) {
    const auto p = points(s, s.faces[i]);
    ASSERT_EQ(p.size(), 3u);
    for (int k = 0; k < 3; ++k) expectVec(p[k], want[i][k], kRound, "face " + std::to_string(i));
    EXPECT_EQ(s.faces[i].sourceLine, lines[i]) << "face " << i;
    EXPECT_EQ(s.faces[i].material, 0);
  }
}

TEST(MgfTransforms, EachArgumentOrderNestingAndMirror) {
  const rg::Scene s = rg::loadMgf(kDir + "/xf.mgf");
  ASSERT_EQ(s.faces.size(), 10u);
  // Images of o = (0,0,0), x = (1,0,0), y = (0,1,0) and the expected front side.
  struct Want { Vec3 o, x, y, normal; const char* what; };
  const Want want[10] = {
      {{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {0, -1, 0}, "-rx 90 (counter-clockwise seen from +x)"},
      {{0, 0, 0}, {0, 0, -1}, {0, 1, 0}, {1, 0, 0}, "-ry 90"},
      {{0, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, 0, 1}, "-rz 90"},
      {{1, 2, 3}, {3, 2, 3}, {1, 4, 3}, {0, 0, 1}, "-s 2 -t 1 2 3: scaled, then translated"},
      {{2, 4, 6}, {4, 4, 6}, {2, 6, 6}, {0, 0, 1}, "-t 1 2 3 -s 2: translated, then scaled"},
      {{0, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, 0, 1}, "-mx keeps the (mirrored) front side"},
      {{1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {0, 0, 1}, "xf -t 1 0 0 around xf -rz 90"},
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, "-i 4 -rz 90: a full turn"},
      {{0, 1, 0}, {0, 2, 0}, {-1, 1, 0}, {0, 0, 1}, "-t 1 0 0 -i 3 -rz 30"},
      {{15, 0, 0}, {18, 0, 0}, {15, 3, 0}, {0, 0, 1}, "-t 5 0 0 -s 3, continued with a backslash"},
  };
  for (int i = 0; i < 10; ++i) {
    const auto p = points(s, s.faces[i]);
    ASSERT_EQ(p.size(), 3u);
    // A mirrored face is reversed: (y, x, o) instead of (o, x, y).
    const bool mirrored = i == 5;
    expectVec(p[mirrored ? 2 : 0], want[i].o, kRound, want[i].what);
    expectVec(p[1], want[i].x, kRound, want[i].what);
    expectVec(p[mirrored ? 0 : 2], want[i].y, kRound, want[i].what);
    expectVec(glm::normalize(newell(p)), want[i].normal, kRound, want[i].what);
  }
}

TEST(MgfTransforms, ArraysOfInstances) {
  const rg::Scene s = rg::loadMgf(kDir + "/arrays.mgf");
  ASSERT_EQ(s.faces.size(), 12u);
  // "xf -t -1 0 0 -a 3 -t 2 0 0 -a 2 -t 0 0 5": instance (i, j) at (-1 + 2i, 0, 5j), the first
  // index varying fastest.
  for (int j = 0, f = 0; j < 2; ++j)
    for (int i = 0; i < 3; ++i, ++f) {
      const auto p = points(s, s.faces[f]);
      const Vec3 o(-1 + 2 * i, 0, 5 * j);
      expectVec(p[0], o, kRound, "instance " + std::to_string(f));
      expectVec(p[1], o + Vec3(1, 0, 0), kRound, "instance " + std::to_string(f));
      expectVec(p[2], o + Vec3(0, 1, 0), kRound, "instance " + std::to_string(f));
      EXPECT_EQ(s.faces[f].sourceLine, 10);
    }
  // "i sub/tri.mgf -a 2 -mx": tri.mgf's two triangles as they are, then mirrored (and reversed,
  // facing +z still).
  const double size[4] = {2, 1, 2, 1};
  for (int f = 6; f < 10; ++f) {
    const auto p = points(s, s.faces[f]);
    const double sx = f < 8 ? 1 : -1;
    expectVec(p[f < 8 ? 1 : 1], Vec3(sx * size[f - 6], 0, 0), kRound, "included instance");
    expectVec(glm::normalize(newell(p)), Vec3(0, 0, 1), kRound, "included instance");
    EXPECT_EQ(s.faces[f].sourceLine, 12);
  }
  // "xf -a 2 -t 2 0 0 -i 1 -t 0 0 10": instances at (0, 0, 10) and (2, 0, 10), as Radiance's
  // xform reads "-i 1" after an array (its manual's example of a global translation).
  for (int f = 10; f < 12; ++f) {
    const auto p = points(s, s.faces[f]);
    expectVec(p[0], Vec3(2 * (f - 10), 0, 10), kRound, "array then -i 1");
  }
}

// ---------------------------------------------------------------------------------------
// Primitives: the tessellated area against the exact area of the inscribed polygons (the
// vertices lie on the surface; every polygon is planar), and that against the analytic area:
// an N-segment circle's inscribed polygon has sin(x)/x of its length (x = pi/N), so the
// deficit per curved direction is below x^2/6; below x^2 for the sphere's and torus's two.

struct Primitive {
  double area = 0;
  size_t faces = 0;
  std::vector<std::vector<Vec3>> polys;
};

std::map<std::string, Primitive> primitives(const rg::Scene& s) {
  std::map<std::string, Primitive> m;
  for (const auto& [name, faces] : byMaterial(s))
    for (const rg::Face* f : faces) {
      Primitive& p = m[name];
      p.polys.push_back(points(s, *f));
      p.area += 0.5 * glm::length(newell(p.polys.back()));
      p.faces++;
    }
  return m;
}

TEST(MgfPrimitives, TessellatedAreasAndOrientation) {
  const rg::Scene s = rg::loadMgf(kDir + "/primitives.mgf");
  auto prim = primitives(s);
  const int N = rg::kMgfCircleSegments;
  const double x = kPi / N, sx = std::sin(x), cx = std::cos(x);
  auto deficit = [](double area, double exact) { return 1.0 - area / exact; };

  // Sphere of radius 2 at (1,2,3): N around, N/2 bands, each band N planar trapezoids.
  {
    const double R = 2, M = N / 2;
    double exact = 0;
    for (int j = 0; j < M; ++j) {
      const double t0 = kPi * j / M, t1 = kPi * (j + 1) / M;
      const double h = std::hypot(R * (std::cos(t0) - std::cos(t1)), R * (std::sin(t0) - std::sin(t1)) * cx);
      exact += N * (std::sin(t0) + std::sin(t1)) * R * sx * h;
    }
    const Primitive& p = prim.at("sphere");
    EXPECT_EQ(p.faces, size_t(N * M));
    EXPECT_NEAR(p.area, exact, kRound * exact);
    const double d = deficit(p.area, 4 * kPi * R * R);
    EXPECT_GT(d, 0.0);
    EXPECT_LT(d, x * x);
    for (const auto& poly : p.polys) EXPECT_GT(glm::dot(newell(poly), centroid(poly) - Vec3(1, 2, 3)), 0.0);
    for (const auto& poly : p.polys)
      for (const auto& v : poly) EXPECT_NEAR(glm::length(v - Vec3(1, 2, 3)), R, kRound);
    for (const auto& poly : prim.at("insphere").polys)  // negative radius: facing inward
      EXPECT_LT(glm::dot(newell(poly), centroid(poly) - Vec3(1, 2, 3)), 0.0);
  }
  // Cylinder r = 1.5 from (0,0,0) to (0,0,3): N rectangles, exactly sin(x)/x of 2 pi r H.
  {
    const Primitive& p = prim.at("cylinder");
    EXPECT_EQ(p.faces, size_t(N));
    EXPECT_NEAR(p.area, N * 2 * 1.5 * sx * 3, kRound);
    EXPECT_NEAR(p.area / (2 * kPi * 1.5 * 3), sx / x, kRound);
    for (const auto& poly : p.polys) {
      Vec3 radial = centroid(poly);
      radial.z = 0;
      EXPECT_GT(glm::dot(newell(poly), radial), 0.0);
      EXPECT_NEAR(newell(poly).z, 0.0, kRound);
    }
  }
  // Cones from (0,0,0) to (0,0,3): trapezoids between the radii 2 and 1 (triangles from an apex
  // of radius 0), their height the slant between the chords' midpoints.
  auto coneArea = [&](double r1, double r2, double H) {
    return N * (r1 + r2) * sx * std::sqrt(H * H + (r1 - r2) * (r1 - r2) * cx * cx);
  };
  for (const char* name : {"cone", "apex", "incone"}) {
    const double r1 = std::string(name) == "apex" ? 0 : 2;
    const Primitive& p = prim.at(name);
    EXPECT_EQ(p.faces, size_t(N)) << name;
    EXPECT_NEAR(p.area, coneArea(r1, 1, 3), kRound) << name;
    const double analytic = kPi * (r1 + 1) * std::sqrt(9 + (r1 - 1) * (r1 - 1));
    EXPECT_GT(deficit(p.area, analytic), 0.0) << name;
    // The chords have sin(x)/x of the circles' length and the slant is at least cos(x) of the
    // true one: deficit <= 1 - sin(2x)/(2x) <= (2x)^2/6.
    EXPECT_LT(deficit(p.area, analytic), 2 * x * x / 3) << name;
    for (const auto& poly : p.polys) {
      Vec3 radial = centroid(poly);
      radial.z = 0;
      const double side = glm::dot(newell(poly), radial);
      if (std::string(name) == "incone") EXPECT_LT(side, 0.0);
      else EXPECT_GT(side, 0.0) << name;
    }
  }
  // Rings about (0,0,0) with the normal +z: a disk of N triangles, an annulus of N trapezoids.
  {
    const Primitive& disk = prim.at("disk");
    EXPECT_EQ(disk.faces, size_t(N));
    EXPECT_NEAR(disk.area, 0.5 * N * 4 * std::sin(2 * x), kRound);
    EXPECT_NEAR(disk.area / (kPi * 4), std::sin(2 * x) / (2 * x), kRound);
    const Primitive& ann = prim.at("annulus");
    EXPECT_EQ(ann.faces, size_t(N));
    EXPECT_NEAR(ann.area, 0.5 * N * 3 * std::sin(2 * x), kRound);
    for (const auto* p : {&disk, &ann})
      for (const auto& poly : p->polys) expectVec(glm::normalize(newell(poly)), Vec3(0, 0, 1), kRound, "ring normal");
  }
  // Torus about the z axis with inner radius 1 and outer 3: major radius 2, tube radius 1.
  {
    const double R = 2, a = 1;
    double exact = 0;
    for (int j = 0; j < N; ++j) {
      const double p0 = 2 * kPi * j / N, p1 = 2 * kPi * (j + 1) / N;
      const double r0 = R + a * std::cos(p0), r1 = R + a * std::cos(p1);
      exact += N * (r0 + r1) * sx * std::hypot((r0 - r1) * cx, a * (std::sin(p0) - std::sin(p1)));
    }
    const Primitive& p = prim.at("torus");
    EXPECT_EQ(p.faces, size_t(N * N));
    EXPECT_NEAR(p.area, exact, kRound * exact);
    const double d = deficit(p.area, 4 * kPi * kPi * R * a);
    EXPECT_GT(d, 0.0);
    EXPECT_LT(d, x * x);
    auto tubeSide = [&](const std::vector<Vec3>& poly) {  // > 0: facing away from the tube's core
      const Vec3 c = centroid(poly);
      const Vec3 core = R * glm::normalize(Vec3(c.x, c.y, 0));
      return glm::dot(newell(poly), c - core);
    };
    for (const auto& poly : p.polys) EXPECT_GT(tubeSide(poly), 0.0);
    for (const auto& poly : prim.at("intorus").polys) EXPECT_LT(tubeSide(poly), 0.0);
  }
  // Prism: the unit square extruded by 2 behind its front side (-z), a closed box of area 10.
  for (const char* name : {"prism", "inprism"}) {
    const Primitive& p = prim.at(name);
    EXPECT_EQ(p.faces, 6u);
    EXPECT_NEAR(p.area, 10.0, kRound) << name;
    const Vec3 mid(0.5, 0.5, std::string(name) == "prism" ? -1.0 : 1.0);
    for (const auto& poly : p.polys) {
      const double side = glm::dot(newell(poly), centroid(poly) - mid);
      if (std::string(name) == "prism") EXPECT_GT(side, 0.0);
      else EXPECT_LT(side, 0.0);
    }
  }
}

TEST(MgfPrimitives, SegmentsParameter) {
  // 8 segments: the cylinder's area is 8 sin(pi/8) / pi of the analytic one, exactly.
  const rg::Scene s = rg::loadMgf(kDir + "/primitives.mgf", 8);
  const auto prim = primitives(s);
  EXPECT_EQ(prim.at("cylinder").faces, 8u);
  EXPECT_EQ(prim.at("sphere").faces, 32u);  // 8 around, 4 bands
  EXPECT_NEAR(prim.at("cylinder").area, 8 * 2 * 1.5 * std::sin(kPi / 8) * 3, kRound);
  for (int bad : {0, 3, 5, 4098})
    EXPECT_THROW(rg::loadMgf(kDir + "/primitives.mgf", bad), rg::Error) << bad;
}

TEST(MgfPrimitives, MeshAndTransformedSphere) {
  // The scene goes through the mesher as the CLI does: every face is kept but one. The prism
  // and the inward prism share their unit square at z = 0, facing the same way (-z), which
  // the mesher drops from the second as a repeat (it would count that square's light twice).
  const rg::Scene s = rg::loadMgf(kDir + "/primitives.mgf");
  const rg::PatchMesh mesh = rg::meshScene(s);
  EXPECT_EQ(mesh.report.droppedDegenerate, 0);
  EXPECT_EQ(mesh.report.droppedSelfIntersecting, 0);
  EXPECT_EQ(mesh.report.droppedDuplicate, 1);
  double area = 0;
  for (const auto& [name, p] : primitives(s)) area += p.area;
  EXPECT_NEAR(mesh.totalArea(), area - 1.0, 1e-9 * area);

  // A mirrored, scaled sphere stays outward-facing, with its radius scaled.
  TempDir d;
  const rg::Scene m = rg::loadMgf(d.write("m.mgf", "v c =\n\tp 1 0 0\nxf -my -s 3\nsph c 1\nxf\n"));
  for (const auto& f : m.faces) {
    const auto p = points(m, f);
    EXPECT_GT(glm::dot(newell(p), centroid(p) - Vec3(3, 0, 0)), 0.0);
    for (const auto& v : p) EXPECT_NEAR(glm::length(v - Vec3(3, 0, 0)), 3.0, kRound);
  }
}

// ---------------------------------------------------------------------------------------
// Colours and materials

TEST(MgfColours, ChromaticitiesSpectraTemperatureAndMix) {
  const rg::Scene s = rg::loadMgf(kDir + "/colours.mgf");
  std::map<std::string, const rg::Material*> m;
  for (const auto& mat : s.materials) m[mat.name] = &mat;
  ASSERT_EQ(m.size(), 7u);

  // The default colour and cxy (1/3, 1/3) are the equal-energy white: grey, RGB = rd.
  expectRgb(m.at("plain")->reflectance, RGB(0.5), kRound, "default colour");
  expectRgb(m.at("greyxy")->reflectance, RGB(0.4), kRound, "cxy 1/3 1/3");
  // A flat spectrum: the table's sums of x, y and z agree to 1.1e-5 relative, so grey to that.
  expectRgb(m.at("flat")->reflectance, RGB(0.3), 0.3 * 3e-5, "flat cspec");
  // A ramp from 0 at 400 nm to 1 at 700 nm (0 outside), summed over the CIE 1931 table's 5 nm
  // samples (by hand, outside the reader): chromaticity (0.44449191250126885, 0.4151244245668054).
  // Back to XYZ: Y = rd, and that x, y (to the rounding of the matrices and sums).
  {
    const Vec3 xyz = xyzOf(m.at("ramp")->reflectance);
    EXPECT_NEAR(xyz.y, 0.2, kRound);
    const double sum = xyz.x + xyz.y + xyz.z;
    EXPECT_NEAR(xyz.x / sum, 0.44449191250126885, 1e-9);
    EXPECT_NEAR(xyz.y / sum, 0.4151244245668054, 1e-9);
  }
  // The red primary: pure red, r = rd / Y(red primary).
  expectRgb(m.at("red")->reflectance, RGB(0.1 / kRedLuminance, 0, 0), kRound, "red primary");
  // cmix 1 red 1 white: the mean of their XYZ at Y = 1, so the mean of their RGB.
  expectRgb(m.at("pink")->reflectance, RGB(0.05 / kRedLuminance + 0.05, 0.05, 0.05), kRound, "cmix");
  // cct 2863.5: CIE illuminant A, (x, y) = (0.44757, 0.40745), to 1e-3 (A is tabulated from
  // 300 to 830 nm; the reader integrates 380 to 780 nm in 5 nm steps).
  {
    const rg::Material& lamp = *m.at("lamp");
    const Vec3 xyz = xyzOf(lamp.reflectance);
    EXPECT_NEAR(xyz.y, 0.2, kRound);
    const double sum = xyz.x + xyz.y + xyz.z;
    EXPECT_NEAR(xyz.x / sum, 0.44757, 1e-3);
    EXPECT_NEAR(xyz.y / sum, 0.40745, 1e-3);
    // ed 1000 lm/m^2: radiance 1000 / (pi * 179) W m^-2 sr^-1 in luminance, same chromaticity.
    const Vec3 e = xyzOf(lamp.emission);
    EXPECT_NEAR(e.y, 1000 / (kPi * 179), kRound);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(e[i] / e.y, xyz[i] / xyz.y, kRound);
  }
  for (const auto& [name, mat] : m)
    if (name != "lamp") EXPECT_TRUE(mat->emission.isBlack()) << name;
}

TEST(MgfColours, OutOfGamutAndTooSaturatedAreDesaturatedKeepingLuminance) {
  TempDir d;
  const std::string tri = "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\n";
  const rg::Scene s = rg::loadMgf(d.write(
      "g.mgf", tri + "c red =\n\tcxy 0.64 0.33\nm red =\n\trd 0.5\nf a b c\n"        // r would be 1.95
                     "c green =\n\tcxy 0.1 0.8\nm green =\n\trd 0.1\nf a b c\n"     // outside the gamut
                     "m white =\n\tc\n\trd 1\nf a b c\n"                            // grey rd 1
                     "c dip =\n\tcspec 380 780 1 -0.1 1\nm dip =\n\trd 0.2\nf a b c\n"));  // negative sample
  ASSERT_EQ(s.materials.size(), 4u);
  // The red primary at luminance 0.5, desaturated toward grey 0.5 until r = 0.999: g = b, and
  // Y(red) * 0.999 + (1 - Y(red)) * g = 0.5.
  const RGB red = s.materials[0].reflectance;
  EXPECT_NEAR(red.r, 0.999, kRound);
  EXPECT_NEAR(red.g, (0.5 - kRedLuminance * 0.999) / (1 - kRedLuminance), kRound);
  EXPECT_NEAR(red.b, red.g, kRound);
  // (0.1, 0.8) is outside the gamut: its lowest channel comes to 0, its luminance stays 0.1 and
  // its chromaticity moves toward the white point's (1/3, 1/3) along the line between them.
  const RGB green = s.materials[1].reflectance;
  EXPECT_NEAR(std::fmin(green.r, std::fmin(green.g, green.b)), 0.0, kRound);
  const Vec3 g = xyzOf(green);
  EXPECT_NEAR(g.y, 0.1, kRound);
  const double gx = g.x / (g.x + g.y + g.z), gy = g.y / (g.x + g.y + g.z);
  EXPECT_NEAR((gx - 1.0 / 3) * (0.8 - 1.0 / 3) - (gy - 1.0 / 3) * (0.1 - 1.0 / 3), 0.0, 1e-9);
  EXPECT_GT(gy, 1.0 / 3);
  EXPECT_LT(gy, 0.8);
  // rd 1 in grey: 0.999, RadGather's reflectances being below 1.
  expectRgb(s.materials[2].reflectance, RGB(0.999), 0.0, "rd 1");
  // Negative spectral values are accepted (as in the CIE daylight components).
  EXPECT_NEAR(xyzOf(s.materials[3].reflectance).y, 0.2, kRound);
}

TEST(MgfMaterials, ContextsTemplatesAndRedefinition) {
  const rg::Scene s = rg::loadMgf(kDir + "/materials.mgf");
  ASSERT_EQ(s.faces.size(), 7u);
  auto mat = [&](int face) -> const rg::Material& { return s.materials[s.faces[face].material]; };
  // Before any m: MGF's default material, black.
  EXPECT_EQ(mat(0).name, "default");
  expectRgb(mat(0).reflectance, RGB(0.0), 0.0, "default material");
  EXPECT_TRUE(mat(0).emission.isBlack());
  // rd 0.25; sides, rs, ts, td, ir are accepted and leave the diffuse part alone.
  EXPECT_EQ(mat(1).name, "grey");
  expectRgb(mat(1).reflectance, RGB(0.25), kRound, "grey");
  // "m light = grey" copies grey, then ed 314.159 lm/m^2 = radiance 314.159 / (pi 179).
  EXPECT_EQ(mat(2).name, "light");
  expectRgb(mat(2).reflectance, RGB(0.25), kRound, "light");
  expectRgb(mat(2).emission, RGB(314.159 / (kPi * 179)), kRound, "light emission");
  // "m grey" selects grey again: the same scene material.
  EXPECT_EQ(s.faces[3].material, s.faces[1].material);
  // "m" alone: the default material again.
  EXPECT_EQ(s.faces[4].material, s.faces[0].material);
  // "m grey =" redefines grey: a second scene material of that name.
  EXPECT_EQ(mat(5).name, "grey#2");
  expectRgb(mat(5).reflectance, RGB(0.75), kRound, "grey redefined");
  // Nested objects change nothing.
  EXPECT_EQ(s.faces[6].material, s.faces[2].material);
  EXPECT_EQ(s.materials.size(), 4u);
}

TEST(MgfMaterials, CameraCommentAndLoadSceneDispatch) {
  TempDir d;
  const std::string text =
      "# radgather-camera eye 0 0 5 target 0 0 0 up 0 1 0 fovy 45\n"
      "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\nf a b c\n";
  const rg::Scene s = rg::loadScene(d.write("t.MGF", text));
  ASSERT_EQ(s.faces.size(), 1u);
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->eye, Vec3(0, 0, 5));
  EXPECT_EQ(s.camera->fovyDeg, 45.0);
}

TEST(MgfRoom, DataSceneLoadsAndMeshes) {
  // Data/mgf_room.mgf, the MGF scene the CLI renders: room, lamp, table, sphere, torus.
  const rg::Scene s = rg::loadScene(std::string(RG_DATA_DIR) + "/mgf_room.mgf");
  const int N = rg::kMgfCircleSegments;
  // 6 walls, the lamp's disk, the table top (a prism), 4 legs, the sphere, the torus.
  EXPECT_EQ(s.faces.size(), size_t(6 + N + 6 + 4 * N + N * N / 2 + N * N));
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->up, Vec3(0, 0, 1));
  int emitters = 0;
  for (const auto& m : s.materials)
    if (!m.emission.isBlack()) {
      ++emitters;
      EXPECT_EQ(m.name, "lamp");
      EXPECT_NEAR(xyzOf(m.emission).y, 11000 / (kPi * 179), 1e-9);  // ed 11000 lm/m^2
    }
  EXPECT_EQ(emitters, 1);
  const rg::PatchMesh mesh = rg::meshScene(s);
  EXPECT_EQ(mesh.report.droppedDegenerate + mesh.report.droppedSelfIntersecting, 0);
  // The room's inside: floor and ceiling 4 x 3, walls 2.6 high around 14 m.
  double room = 0;
  for (int f = 0; f < 6; ++f) room += 0.5 * glm::length(newell(points(s, s.faces[f])));
  EXPECT_NEAR(room, 2 * 12 + 2.6 * 14, kRound);
}

// ---------------------------------------------------------------------------------------
// Errors

TEST(MgfErrors, IncludeChain) {
  const std::string b = kDir + "/bad/";
  EXPECT_EQ(loadError(b + "chain_top.mgf"),
            b + "level2.mgf:3: unknown vertex 'v9' (included from " + b + "level1.mgf:2, from " + b +
                "chain_top.mgf:4)");
  EXPECT_EQ(loadError(b + "cycle_a.mgf"), b + "cycle_b.mgf:3: include cycle: '" + b +
                                              "cycle_a.mgf' is already being read (included from " + b +
                                              "cycle_a.mgf:1)");
  const std::string missing = loadError(b + "missing_include.mgf");
  expectContains(missing, {b + "missing_include.mgf:3: cannot open include file '" + b + "no_such_file.mgf'"});
  EXPECT_EQ(loadError(b + "unclosed_top.mgf"),
            b + "unclosed_xf.mgf: 1 xf transform(s) not ended at the end of the file (an 'xf' line without "
                "arguments ends one) (included from " + b + "unclosed_top.mgf:1)");
  try {
    rg::loadMgf(b + "missing_include.mgf");
  } catch (const rg::Error& e) {
    EXPECT_EQ(e.kind(), rg::ErrorKind::IO);
  }
  try {
    rg::loadMgf(kDir + "/no_such_scene.mgf");
    ADD_FAILURE() << "no throw";
  } catch (const rg::Error& e) {
    EXPECT_EQ(e.kind(), rg::ErrorKind::IO);
    expectContains(e.what(), {"cannot open", "no_such_scene.mgf"});
  }
}

// Nested arrays multiply: three nested "xf -a 1000" around one face ask for 1e9 faces and 2e9
// entity reads from a 100-byte file. Each bound of MgfLimits stops it with an input error at the
// line where it is passed (small bounds here, so that the test is quick under the sanitizers too).
TEST(MgfErrors, RepetitionIsBounded) {
  TempDir dir;
  const std::string path = dir.write("bomb.mgf",
                                     "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\n"
                                     "xf -a 1000\nxf -a 1000\nxf -a 1000\nf a b c\nxf\nxf\nxf\n");
  auto errorOf = [&](const rg::MgfLimits& limits) -> std::string {
    try {
      rg::loadMgf(path, rg::kMgfCircleSegments, limits);
    } catch (const rg::Error& e) {
      EXPECT_EQ(e.kind(), rg::ErrorKind::Input);
      return e.what();
    }
    return "no error";
  };
  rg::MgfLimits faces;
  faces.maxFaces = 5000;
  EXPECT_EQ(errorOf(faces), path + ":10: the scene has more than 5000 faces or 2147483647 vertices");
  rg::MgfLimits entities;
  entities.maxEntities = 5000;
  EXPECT_EQ(errorOf(entities), path + ":11: more than 5000 entities read (arrays or includes repeat too much)");
  // Within the bounds the same file reads: 10 x 10 x 10 instances are 1000 faces.
  rg::MgfLimits enough;
  enough.maxFaces = 1000;
  enough.maxEntities = 4000;
  const rg::Scene s = rg::loadMgf(dir.write("small.mgf", "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\n"
                                                          "xf -a 10\nxf -a 10\nxf -a 10\nf a b c\nxf\nxf\nxf\n"),
                                  rg::kMgfCircleSegments, enough);
  EXPECT_EQ(s.faces.size(), 1000u);
}

// Unknown entities are skipped with a warning naming file:line (RenderPark's hospital has a bare
// "0 0 0" where "p 0 0 0" was meant; mgflib and RenderPark skip it too), and the rest is read.
TEST(MgfErrors, UnknownEntitiesAreSkippedWithAWarning) {
  TempDir dir;
  const std::string path = dir.write("u.mgf", "v a =\n\t0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\nbogus 1 2\nf a b c\n");
  const rg::Scene s = rg::loadMgf(path);
  ASSERT_EQ(s.faces.size(), 1u);
  EXPECT_EQ(s.vertices[size_t(s.faces[0].vertices[0])], Vec3(0.0));  // 'a' kept the origin
  ASSERT_EQ(s.warningCount, 2u);
  ASSERT_EQ(s.warnings.size(), 2u);
  EXPECT_EQ(s.warnings[0], path + ":2: unknown entity '0' skipped (not an MGF 2.0 entity)");
  EXPECT_EQ(s.warnings[1], path + ":7: unknown entity 'bogus' skipped (not an MGF 2.0 entity)");
}

// A colour without luminance makes the rd or ed that uses it black, with a warning (RenderPark's
// hospital: "cxy 0.4 0" for a purple lamp).
TEST(MgfErrors, ColoursWithoutLuminanceGiveBlackWithAWarning) {
  TempDir dir;
  const std::string tri = "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\n";
  const std::string path = dir.write("c.mgf", tri + "c p =\n\tcxy 0.4 0\nm y =\n\trd 0.999\n\ted 10\nf a b c\n");
  const rg::Scene s = rg::loadMgf(path);
  ASSERT_EQ(s.faces.size(), 1u);
  const rg::Material& m = s.materials[size_t(s.faces[0].material)];
  EXPECT_EQ(m.reflectance.maxc(), 0.0);
  EXPECT_EQ(m.emission.maxc(), 0.0);
  ASSERT_EQ(s.warningCount, 2u);
  expectContains(s.warnings[0], {path + ":10: material 'y': the colour in effect has no luminance, so its rd is black"});
  expectContains(s.warnings[1], {path + ":11: material 'y': the colour in effect has no luminance, so its ed is black"});
}

TEST(MgfErrors, OneMessagePerKindOfBadInput) {
  const std::string tri = "v a =\n\tp 0 0 0\nv b =\n\tp 1 0 0\nv c =\n\tp 0 1 0\n";  // lines 1-6
  struct Case { std::string text; int line; std::string message; };
  const Case cases[] = {
      {tri + "f a b\n", 7, "face needs at least 3 vertices, got 2"},
      {tri + "f a b d\n", 7, "unknown vertex 'd'"},
      {"v a =\n\tp 0 x 0\n", 2, "coordinate 'x' is not a number"},
      {"v a =\n\tp 0 nan 0\n", 2, "non-finite coordinate 'nan'"},
      {"v a =\n\tp 0 0\n", 2, "p needs 3 arguments (x y z), got 2"},
      {"ies lamp.ies\n", 1, "ies (IES luminaire data) is not supported"},
      {tri + "fh a b c\n", 7, "fh (faces with holes) is not supported"},
      {"xf -a 0 -t 1 0 0\n", 1, "-a needs a number of instances (an integer in [1, 1000000]), got '0'"},
      {"xf -t 1 0\n", 1, "transform '-t' needs 3 numbers"},
      {"xf -q\n", 1, "unknown transform argument '-q'"},
      {"xf -s -1\n", 1, "scale factor '-1' must be positive"},
      {"xf\n", 1, "xf without arguments ends a transform, but none is open in this file"},
      {"o\n", 1, "o without a name ends an object, but no object is open"},
      {"m nosuch\n", 1, "unknown material 'nosuch'"},
      {"m x = nosuch\n", 1, "unknown material 'nosuch' as template"},
      {"c nosuch\n", 1, "unknown colour 'nosuch'"},
      {"m x =\n\trd 1.5\n", 2, "diffuse reflectance '1.5' is outside [0, 1]"},
      {"c x =\n\tcxy 0.7 0.4\n", 2, "chromaticity (0.69999999999999996, 0.40000000000000002) is not valid"},
      {"c x =\n\tcspec 380 780 1\n", 2, "cspec needs the wavelength range and at least 2 values"},
      {"c x =\n\tcmix 1 x 1\n", 2, "cmix needs pairs"},
      {"m x =\n\ted -1\n", 2, "diffuse emittance '-1' is outside [0, "},
      {"sides 3\n", 1, "sides must be 1 or 2"},
      {tri + "sph a 0\n", 7, "sphere radius is zero"},
      {tri + "cone a 1 b -1\n", 7, "cone radii have opposite signs"},
      {tri + "cyl a 1 a\n", 7, "the axis has zero length: vertices 'a' and 'a' are at the same point"},
      {tri + "ring a 0 1\n", 7, "ring centre vertex 'a' has no normal"},
      {tri + "torus a 1 2\n", 7, "torus centre vertex 'a' has no normal"},
      {tri + "\tn 0 0 1\nring c 2 1\n", 8, "ring radii must satisfy 0 <= inner < outer"},
      {tri + "prism a b c 0\n", 7, "prism length is zero"},
      {tri + "f a b \\\n  c d\n", 7, "unknown vertex 'd'"},  // continued: the first line's number
      {"# radgather-camera eye 0 0 1\n", 1, "malformed radgather-camera line"},
  };
  TempDir d;
  int i = 0;
  for (const Case& c : cases) {
    const std::string path = d.write("bad" + std::to_string(i++) + ".mgf", c.text);
    const std::string msg = loadError(path);
    EXPECT_EQ(msg.rfind(path + ":" + std::to_string(c.line) + ": ", 0), 0u) << msg;
    expectContains(msg, {c.message});
  }
  // Unused, a colour without luminance is no error.
  EXPECT_NO_THROW(rg::loadMgf(d.write("unused.mgf", "c p =\n\tcxy 0.4 0\n" + tri + "f a b c\n")));
  // No faces at all.
  EXPECT_EQ(loadError(d.write("empty.mgf", "# nothing\n" + tri)), d.file("empty.mgf") + ": empty scene: no faces");
}

TEST(MgfErrors, RandomBytesNeverCrash) {
  TempDir d;
  std::mt19937 rng(7);
  const std::string alphabet = "fvpncmrdxi-=0123456789. \n\t\\#abcsphtorusringcone";
  for (int k = 0; k < 200; ++k) {
    std::string text;
    const int n = 1 + static_cast<int>(rng() % 200);
    for (int j = 0; j < n; ++j) text += alphabet[rng() % alphabet.size()];
    try {
      rg::loadMgf(d.write("r.mgf", text));
    } catch (const rg::Error&) {
    }
  }
}

}  // namespace
