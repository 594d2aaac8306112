// Tests of rg::loadObj / rg::validateScene: the Cornell box data set, the OBJ features
// RadGather relies on, and one test per class of bad input (each checking the message).
#include "scene/Meshing.h"
#include "scene/Scene.h"
#include "Error.h"
#include "TestScenes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#ifndef RG_DATA_DIR
#error "RG_DATA_DIR must be defined to the absolute path of the Data directory"
#endif

namespace fs = std::filesystem;

namespace {

struct TempDir : rgtest::ScopedTempDir {
  TempDir() : ScopedTempDir("radgather-sceneio") {}
};

/// Message of the rg::Error that loadObj(path) throws ("" and a test failure if none).
std::string loadError(const std::string& path) {
  return rgtest::loadErrorOf([](const std::string& p) { rg::loadObj(p); }, path, "loadObj");
}

std::string validateError(const rg::Scene& s) {
  try {
    rg::validateScene(s);
  } catch (const rg::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "validateScene did not throw";
  return "";
}

using rgtest::expectContains;

rg::Polygon polygonOf(const rg::Scene& s, const rg::Face& f) {
  rg::Polygon p;
  EXPECT_EQ(f.vertices.size(), 4u);
  p.n = static_cast<int>(f.vertices.size());
  for (int i = 0; i < p.n && i < 4; ++i) p.v[i] = s.vertices[f.vertices[i]];
  return p;
}

const std::string kMtl =
    "newmtl white\n"
    "Kd 0.5 0.5 0.5\n"
    "newmtl lamp\n"
    "Kd 0.1 0.2 0.3\n"
    "Ke 10 20 30\n";

const std::string kTriangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

// ---------------------------------------------------------------------------------------
// Cornell box

TEST(SceneIO, CornellBox) {
  const std::string path = std::string(RG_DATA_DIR) + "/cornell_box.obj";
  const rg::Scene s = rg::loadObj(path);

  EXPECT_EQ(s.source, path);
  ASSERT_EQ(s.faces.size(), 16u);  // 5 walls + light + 2 x (top + 4 sides)
  EXPECT_EQ(s.vertices.size(), 40u);
  ASSERT_EQ(s.materials.size(), 4u);  // every face has a usemtl: no "default" material

  // Materials, exactly as written in cornell_box.mtl.
  const rg::Material& white = s.materials[0];
  const rg::Material& red = s.materials[1];
  const rg::Material& green = s.materials[2];
  const rg::Material& light = s.materials[3];
  EXPECT_EQ(white.name, "white");
  EXPECT_EQ(red.name, "red");
  EXPECT_EQ(green.name, "green");
  EXPECT_EQ(light.name, "light");
  EXPECT_EQ(white.reflectance.r, 0.73);
  EXPECT_EQ(white.reflectance.g, 0.73);
  EXPECT_EQ(white.reflectance.b, 0.73);
  EXPECT_TRUE(white.emission.isBlack());
  EXPECT_EQ(red.reflectance.r, 0.63);
  EXPECT_EQ(red.reflectance.g, 0.065);
  EXPECT_EQ(red.reflectance.b, 0.05);
  EXPECT_TRUE(red.emission.isBlack());
  EXPECT_EQ(green.reflectance.r, 0.14);
  EXPECT_EQ(green.reflectance.g, 0.45);
  EXPECT_EQ(green.reflectance.b, 0.091);
  EXPECT_TRUE(green.emission.isBlack());
  EXPECT_EQ(light.reflectance.r, 0.78);
  EXPECT_EQ(light.reflectance.g, 0.78);
  EXPECT_EQ(light.reflectance.b, 0.78);
  EXPECT_EQ(light.emission.r, 17.0);
  EXPECT_EQ(light.emission.g, 12.0);
  EXPECT_EQ(light.emission.b, 4.0);

  // Camera from the "# radgather-camera" comment.
  ASSERT_TRUE(s.camera.has_value());
  EXPECT_EQ(s.camera->eye, rg::Vec3(278, 273, -800));
  EXPECT_EQ(s.camera->target, rg::Vec3(278, 273, 0));
  EXPECT_EQ(s.camera->up, rg::Vec3(0, 1, 0));
  EXPECT_EQ(s.camera->fovyDeg, 39.3077);

  // Face order of the file: floor, ceiling, back, green, red, light, short block
  // (top, 4 sides), tall block (top, 4 sides).
  const int expectedMaterial[16] = {0, 0, 0, 2, 1, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(s.faces[i].material, expectedMaterial[i]) << "face " << i;
    EXPECT_EQ(s.faces[i].vertices.size(), 4u) << "face " << i;  // quads stay quads
  }

  // sourceLine points at the "f" line of each face, in increasing order.
  {
    std::ifstream in(path);
    std::vector<std::string> lines;
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    int prev = 0;
    for (const rg::Face& f : s.faces) {
      ASSERT_GT(f.sourceLine, prev);
      ASSERT_LE(f.sourceLine, static_cast<int>(lines.size()));
      EXPECT_EQ(lines[f.sourceLine - 1].substr(0, 2), "f ") << "line " << f.sourceLine;
      prev = f.sourceLine;
    }
  }

  // Geometry: green wall at x = 0, red wall at x in [549.6, 556], light at y = 548.7,
  // 0.1 mm below the ceiling, 130 x 105 mm.
  for (int v : s.faces[3].vertices) EXPECT_EQ(s.vertices[v].x, 0.0);
  for (int v : s.faces[4].vertices) {
    EXPECT_GE(s.vertices[v].x, 549.6);
    EXPECT_LE(s.vertices[v].x, 556.0);
  }
  for (int v : s.faces[1].vertices) EXPECT_EQ(s.vertices[v].y, 548.8);
  for (int v : s.faces[5].vertices) EXPECT_EQ(s.vertices[v].y, 548.7);
  EXPECT_NEAR(polygonOf(s, s.faces[5]).area(), 130.0 * 105.0, 1e-6);
  EXPECT_NEAR(polygonOf(s, s.faces[0]).area(), 0.5 * (552.8 + 549.6) * 559.2, 1e-6);

  // Orientation: walls and light face the box centre.
  const rg::Bounds b = s.bounds();
  EXPECT_EQ(b.lo, rg::Vec3(0, 0, 0));
  EXPECT_EQ(b.hi, rg::Vec3(556, 548.8, 559.2));
  const rg::Vec3 centre = 0.5 * (b.lo + b.hi);
  const rg::Vec3 axis[6] = {{0, 1, 0}, {0, -1, 0}, {0, 0, -1}, {1, 0, 0}, {-1, 0, 0}, {0, -1, 0}};
  for (int i = 0; i < 6; ++i) {
    const rg::Polygon p = polygonOf(s, s.faces[i]);
    EXPECT_GT(glm::dot(p.normal(), centre - p.centroid()), 0.0) << "face " << i;
    EXPECT_GT(glm::dot(p.normal(), axis[i]), 0.9999) << "face " << i;
  }
  // Blocks: top up, every face away from its block's centre.
  for (int blk = 0; blk < 2; ++blk) {
    const int first = 6 + 5 * blk;
    rg::Vec3 c(0.0);
    int n = 0;
    std::vector<int> seen;
    for (int i = first; i < first + 5; ++i)
      for (int v : s.faces[i].vertices)
        if (std::find(seen.begin(), seen.end(), v) == seen.end()) {
          seen.push_back(v);
          c += s.vertices[v];
          ++n;
        }
    ASSERT_EQ(n, 8);  // 4 top + 4 bottom corners
    c /= double(n);
    const double topY = blk == 0 ? 165.0 : 330.0;
    for (int v : s.faces[first].vertices) EXPECT_EQ(s.vertices[v].y, topY);
    EXPECT_NEAR(glm::dot(polygonOf(s, s.faces[first]).normal(), rg::Vec3(0, 1, 0)), 1.0, 1e-12);
    for (int i = first; i < first + 5; ++i) {
      const rg::Polygon p = polygonOf(s, s.faces[i]);
      EXPECT_GT(glm::dot(p.normal(), p.centroid() - c), 0.0) << "face " << i;
      if (i > first) {
        EXPECT_NEAR(p.normal().y, 0.0, 1e-12) << "face " << i;  // vertical sides
      }
    }
  }
  EXPECT_NO_THROW(rg::validateScene(s));
}

// ---------------------------------------------------------------------------------------
// OBJ features

TEST(SceneIO, PolygonsIndicesAndDefaultMaterial) {
  TempDir d;
  d.write("m.mtl", kMtl);
  const std::string obj = d.write("s.obj",
      "# a comment\r\n"
      "mtllib m.mtl\r\n"
      "o first\r\n"
      "v 0 0 0\r\n"
      "v 1 0 0 0.5 0.5 0.5\r\n"           // vertex colour: accepted, ignored
      "v 1 1 0\r\n"
      "v 0 1 0   # inline comment\r\n"
      "v 0.5 1.5 0\r\n"
      "vt 0 0\r\nvt 1 0\r\nvt 1 1\r\n"
      "vn 0 0 1\r\n"
      "f 1 2 3 4\r\n"                      // line 13, no usemtl yet: default material
      "\r\n"
      "g second\r\n"
      "usemtl lamp\r\n"
      "s off\r\n"
      "f -5/1/1 -4/2/1 -3/3/1 -1//1 -2\r\n"  // line 18: pentagon, relative indices
      "usemtl white\r\n"
      "f 1/1 2/2 +3/3\r\n"                 // line 20
      "l 1 2\r\n"
      "p 3\r\n"
      "f 6 7 8\r\n"                        // line 23: forward reference to vertices 6-8
      "v 2 0 0\nv 3 0 0\nv 2 1 0\n");
  const rg::Scene s = rg::loadObj(obj);
  EXPECT_EQ(s.vertices.size(), 8u);
  EXPECT_EQ(s.vertices[1], rg::Vec3(1, 0, 0));
  EXPECT_EQ(s.vertices[4], rg::Vec3(0.5, 1.5, 0));
  ASSERT_EQ(s.faces.size(), 4u);

  EXPECT_EQ(s.faces[0].vertices, (std::vector<int>{0, 1, 2, 3}));  // quad stays a quad
  EXPECT_EQ(s.faces[0].sourceLine, 13);
  EXPECT_EQ(s.faces[1].vertices, (std::vector<int>{0, 1, 2, 4, 3}));  // pentagon stays
  EXPECT_EQ(s.faces[1].sourceLine, 18);
  EXPECT_EQ(s.faces[2].vertices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(s.faces[2].sourceLine, 20);
  EXPECT_EQ(s.faces[3].vertices, (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(s.faces[3].sourceLine, 23);

  ASSERT_EQ(s.materials.size(), 3u);  // white, lamp, then the appended default
  EXPECT_EQ(s.materials[0].name, "white");
  EXPECT_EQ(s.materials[1].name, "lamp");
  EXPECT_EQ(s.materials[1].reflectance.g, 0.2);
  EXPECT_EQ(s.materials[1].emission.b, 30.0);
  EXPECT_EQ(s.materials[2].name, "default");
  EXPECT_EQ(s.materials[2].reflectance.r, 0.73);
  EXPECT_EQ(s.materials[2].reflectance.g, 0.73);
  EXPECT_EQ(s.materials[2].reflectance.b, 0.73);
  EXPECT_TRUE(s.materials[2].emission.isBlack());
  EXPECT_EQ(s.faces[0].material, 2);
  EXPECT_EQ(s.faces[1].material, 1);
  EXPECT_EQ(s.faces[2].material, 0);
  EXPECT_EQ(s.faces[3].material, 0);
  EXPECT_FALSE(s.camera.has_value());
}

TEST(SceneIO, NoMtlAllDefault) {
  TempDir d;
  const rg::Scene s = rg::loadObj(d.write("s.obj", kTriangle + "f 1 2 3\n"));
  ASSERT_EQ(s.materials.size(), 1u);
  EXPECT_EQ(s.materials[0].name, "default");
  EXPECT_EQ(s.faces[0].material, 0);
  EXPECT_EQ(s.faces[0].sourceLine, 4);
}

TEST(SceneIO, ZeroAreaFacesAreKept) {
  TempDir d;
  const rg::Scene s = rg::loadObj(d.write("s.obj",
      "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\n"
      "f 1 2 3\n"       // collinear
      "f 1 1 4\n"       // repeated vertex
      "f 1 2 4\n"));
  ASSERT_EQ(s.faces.size(), 3u);  // dropping degenerate faces is the mesher's job
  EXPECT_EQ(s.faces[0].vertices, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(s.faces[1].vertices, (std::vector<int>{0, 0, 3}));
}

// ---------------------------------------------------------------------------------------
// Bad input: every case throws rg::Error naming the file (and line where there is one).

TEST(SceneIOErrors, MissingFile) {
  TempDir d;
  const std::string p = d.path() + "/does_not_exist.obj";
  expectContains(loadError(p), {"cannot open", p, "No such file"});
}

TEST(SceneIOErrors, UnreadableFile) {
  TempDir d;  // a directory cannot be read as an OBJ
  expectContains(loadError(d.path()), {"cannot open", d.path(), "is a directory"});
}

TEST(SceneIOErrors, BadNumber) {
  TempDir d;
  const std::string p = d.write("s.obj", "v 0 0 0\nv 1 abc 2\nv 0 1 0\nf 1 2 3\n");
  expectContains(loadError(p), {p + ":2: ", "'abc' is not a number"});
  const std::string q = d.write("t.obj", "v 0 0 0\nv 1 0 0\nv 0 1.5.2 0\nf 1 2 3\n");
  expectContains(loadError(q), {q + ":3: ", "'1.5.2' is not a number"});
}

TEST(SceneIOErrors, VertexTokenCount) {
  TempDir d;
  const std::string p = d.write("s.obj", "v 0 0\nf 1 1 1\n");
  expectContains(loadError(p), {p + ":1: ", "v needs 3 coordinates", "got 2 values"});
  const std::string q = d.write("t.obj", "v 0 0 0 1\nf 1 1 1\n");
  expectContains(loadError(q), {q + ":1: ", "got 4 values"});
}

TEST(SceneIOErrors, FaceWithTwoVertices) {
  TempDir d;
  const std::string p = d.write("s.obj", kTriangle + "f 1 2\n");
  expectContains(loadError(p), {p + ":4: ", "face needs at least 3 vertices, got 2"});
}

TEST(SceneIOErrors, FaceIndexOutOfRange) {
  TempDir d;
  const std::string p = d.write("s.obj", kTriangle + "f 1 2 99\n");
  expectContains(loadError(p), {p + ":4: ", "'99'", "vertex index 99 is out of range (3 defined"});
  const std::string q = d.write("t.obj", kTriangle + "f -1 -2 -4\n");
  expectContains(loadError(q), {q + ":4: ", "relative vertex index -4 is out of range (3 defined"});
  const std::string r = d.write("u.obj", kTriangle + "vt 0 0\nf 1/1 2/2 3/1\n");
  expectContains(loadError(r), {r + ":5: ", "texture coordinate index 2 is out of range"});
  const std::string z = d.write("z.obj", kTriangle + "f 0 1 2\n");
  expectContains(loadError(z), {z + ":4: ", "index 0 is invalid"});
}

TEST(SceneIOErrors, MalformedFaceToken) {
  TempDir d;
  for (const char* tok : {"1/", "1/x", "a", "1///1", "1.5", "1/1/"}) {
    const std::string p = d.write("s.obj", kTriangle + "f 2 3 " + tok + "\n");
    expectContains(loadError(p), {p + ":4: ", "vertex reference '" + std::string(tok) + "'"});
  }
}

TEST(SceneIOErrors, UnknownKeyword) {
  TempDir d;
  const std::string p = d.write("s.obj", kTriangle + "vx 1 2 3\nf 1 2 3\n");
  expectContains(loadError(p), {p + ":4: ", "unknown keyword 'vx'"});
  const std::string q = d.write("t.obj", "cstype bspline\n" + kTriangle + "f 1 2 3\n");
  expectContains(loadError(q), {q + ":1: ", "unknown keyword 'cstype'"});
}

TEST(SceneIOErrors, NonFiniteCoordinates) {
  TempDir d;
  int i = 0;
  for (const char* bad : {"nan", "inf", "-inf", "1e999", "NaN"}) {
    const std::string p =
        d.write("s" + std::to_string(i++) + ".obj", "v 0 0 0\nv 1 0 0\nv 0 " + std::string(bad) + " 0\nf 1 2 3\n");
    expectContains(loadError(p), {p + ":3: ", "non-finite coordinate '" + std::string(bad) + "'"});
  }
  // Underflow is not an error: 1e-400 is 0, as strtod gives.
  const rg::Scene s = rg::loadObj(d.write("u.obj", "v 0 0 1e-400\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_EQ(s.vertices[0].z, 0.0);
}

TEST(SceneIOErrors, ReflectanceOutOfRange) {
  TempDir d;
  struct Case { const char* kd; const char* expect; };
  const Case cases[] = {
      {"Kd 1.0 0.5 0.5", "reflectance (Kd) channel r = 1 is outside [0,1)"},
      {"Kd 0.5 -0.1 0.5", "reflectance (Kd) channel g = -0.10000000000000001 is outside [0,1)"},
      {"Kd 0.5 0.5 nan", "reflectance (Kd) channel b is not finite"},
  };
  for (const Case& c : cases) {
    const std::string mtl = d.write("m.mtl", "# materials\nnewmtl bad\n" + std::string(c.kd) + "\n");
    const std::string p = d.write("s.obj", "mtllib m.mtl\n" + kTriangle + "usemtl bad\nf 1 2 3\n");
    expectContains(loadError(p), {mtl + ":3: ", "material 'bad'", c.expect});
  }
}

TEST(SceneIOErrors, NegativeEmission) {
  TempDir d;
  const std::string mtl = d.write("m.mtl", "newmtl hot\nKd 0.5 0.5 0.5\nKe -1 2 3\n");
  const std::string p = d.write("s.obj", "mtllib m.mtl\n" + kTriangle + "usemtl hot\nf 1 2 3\n");
  expectContains(loadError(p), {mtl + ":3: ", "material 'hot'", "emission (Ke) channel r = -1 is negative"});
  const std::string mtl2 = d.write("n.mtl", "newmtl hot2\nKe 1 inf 3\n");
  const std::string q = d.write("t.obj", "mtllib n.mtl\n" + kTriangle + "usemtl hot2\nf 1 2 3\n");
  expectContains(loadError(q), {mtl2 + ":2: ", "material 'hot2'", "emission (Ke) channel g is not finite"});
}

TEST(SceneIOErrors, MalformedMtl) {
  TempDir d;
  const std::string obj = "mtllib m.mtl\n" + kTriangle + "usemtl a\nf 1 2 3\n";
  std::string mtl = d.write("m.mtl", "newmtl a\nNs 10\nillum 2\nmap_Kd tex.png\nKd 0.5 0.5\n");
  expectContains(loadError(d.write("s.obj", obj)), {mtl + ":5: ", "Kd needs 3 numbers (r g b), got 2 values"});
  mtl = d.write("m.mtl", "newmtl a\nKe 1 x 1\n");
  expectContains(loadError(d.write("s.obj", obj)), {mtl + ":2: ", "Ke value 'x' is not a number"});
  mtl = d.write("m.mtl", "Kd 0.5 0.5 0.5\nnewmtl a\n");
  expectContains(loadError(d.write("s.obj", obj)), {mtl + ":1: ", "Kd before any newmtl"});
  mtl = d.write("m.mtl", "newmtl\n");
  expectContains(loadError(d.write("s.obj", obj)), {mtl + ":1: ", "newmtl without a material name"});
  mtl = d.write("m.mtl", "newmtl a\nnewmtl a\n");
  expectContains(loadError(d.write("s.obj", obj)), {mtl + ":2: ", "material 'a' is defined twice"});
}

TEST(SceneIOErrors, MissingMtl) {
  TempDir d;
  const std::string p = d.write("s.obj", "# scene\nmtllib nowhere.mtl\n" + kTriangle + "f 1 2 3\n");
  expectContains(loadError(p), {p + ":2: ", "cannot open material library", "nowhere.mtl"});
}

// An mtllib that names the OBJ itself, an MTL that includes another, an OBJ given as the MTL.
TEST(SceneIOErrors, MtllibNamesTheObjOrIncludes) {
  TempDir d;
  const std::string self = d.write("self.obj", "mtllib self.obj\n" + kTriangle + "f 1 2 3\n");
  expectContains(loadError(self), {self + ":1: ", "names this OBJ file itself"});
  const std::string mtl = d.write("inc.mtl", "newmtl a\nKd 0.5 0.5 0.5\nmtllib inc.mtl\n");
  const std::string inc = d.write("inc.obj", "mtllib inc.mtl\n" + kTriangle + "usemtl a\nf 1 2 3\n");
  expectContains(loadError(inc), {mtl + ":3: ", "mtllib inside a material library"});
  // A device as the library (it would be read forever): refused before reading.
  const std::string dev = d.write("dev.obj", "mtllib /dev/zero\n" + kTriangle + "f 1 2 3\n");
  expectContains(loadError(dev), {dev + ":1: ", "/dev/zero", "not a regular file"});
  d.write("other.obj", kTriangle + "f 1 2 3\n");
  const std::string asMtl = d.write("as.obj", "mtllib other.obj\n" + kTriangle + "f 1 2 3\n");
  expectContains(loadError(asMtl), {"other.obj:1: ", "OBJ statement 'v' in a material library"});
}

TEST(SceneIOErrors, UnknownMaterial) {
  TempDir d;
  d.write("m.mtl", kMtl);
  const std::string p = d.write("s.obj", "mtllib m.mtl\n" + kTriangle + "usemtl nosuch\nf 1 2 3\n");
  expectContains(loadError(p), {p + ":5: ", "unknown material 'nosuch'"});
  const std::string q = d.write("t.obj", kTriangle + "usemtl white\nf 1 2 3\n");
  expectContains(loadError(q), {q + ":4: ", "unknown material 'white'", "no mtllib"});
}

TEST(SceneIOErrors, EmptyScene) {
  TempDir d;
  const std::string p = d.write("s.obj", "# nothing but vertices\n" + kTriangle);
  expectContains(loadError(p), {p + ": empty scene: no faces"});
  const std::string q = d.write("t.obj", "");
  expectContains(loadError(q), {q + ": empty scene: no faces"});
}

TEST(SceneIOErrors, MalformedCamera) {
  TempDir d;
  const std::string good = "# radgather-camera eye 1 2 3 target 1 2 4 up 0 1 0 fovy 45";
  {
    const rg::Scene s = rg::loadObj(d.write("ok.obj", good + "\n" + kTriangle + "f 1 2 3\n"));
    ASSERT_TRUE(s.camera.has_value());
    EXPECT_EQ(s.camera->eye, rg::Vec3(1, 2, 3));
    EXPECT_EQ(s.camera->target, rg::Vec3(1, 2, 4));
    EXPECT_EQ(s.camera->fovyDeg, 45.0);
  }
  struct Case { const char* line; const char* expect; };
  const Case cases[] = {
      {"# radgather-camera eye 1 2 3 target 1 2 4 up 0 1 0", "missing 'fovy'"},
      {"# radgather-camera eye 1 2 target 1 2 4 up 0 1 0 fovy 45", "eye needs 3 numbers, got 'target'"},
      {"# radgather-camera eye 1 2 3 target 1 2 4 up 0 1 0 fovy abc", "fovy needs 1 number, got 'abc'"},
      {"# radgather-camera eye 1 2 3 target 1 2 4 up 0 1 0 fovy 180", "fovy 180 must be in (0,180)"},
      {"# radgather-camera eye 1 2 3 target 1 2 4 up 0 1 0 fovy 0", "fovy 0 must be in (0,180)"},
      {"# radgather-camera eye 1 2 3 target 1 2 4 up 0 1 0 fovy 45 zoom 2", "unexpected token 'zoom'"},
      {"# radgather-camera eye 1 2 3 target 1 2 3 up 0 1 0 fovy 45", "eye and target are the same point"},
      {"# radgather-camera eye 1 2 3 target 1 2 4 up 0 0 2 fovy 45", "parallel to the view direction"},
      {"# radgather-camera eye nan 2 3 target 1 2 4 up 0 1 0 fovy 45", "non-finite eye value 'nan'"},
      {"# radgather-cam eye 1 2 3 target 1 2 4 up 0 1 0 fovy 45", "unknown RadGather directive 'radgather-cam'"},
  };
  for (const Case& c : cases) {
    const std::string p = d.write("s.obj", kTriangle + c.line + "\nf 1 2 3\n");
    expectContains(loadError(p), {p + ":4: ", "radgather-", c.expect});
  }
  const std::string p = d.write("t.obj", good + "\n" + good + "\n" + kTriangle + "f 1 2 3\n");
  expectContains(loadError(p), {p + ":2: ", "second radgather-camera line"});
}

// ---------------------------------------------------------------------------------------
// validateScene on scenes built in memory

rg::Scene triangleScene() {
  rg::Scene s;
  s.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  s.materials = {{"m", rg::RGB(0.5), rg::RGB(0.0)}};
  rg::Face f;
  f.vertices = {0, 1, 2};
  s.faces = {f};
  return s;
}

TEST(ValidateScene, AcceptsGoodScene) { EXPECT_NO_THROW(rg::validateScene(triangleScene())); }

TEST(ValidateScene, NaNVertex) {
  rg::Scene s = triangleScene();
  s.vertices[1].y = std::numeric_limits<double>::quiet_NaN();
  expectContains(validateError(s), {"scene: vertex 1 has a non-finite coordinate"});
  s.source = "mem.obj";
  expectContains(validateError(s), {"mem.obj: vertex 1"});
}

TEST(ValidateScene, OtherRules) {
  rg::Scene s = triangleScene();
  s.faces[0].vertices = {0, 1, 3};
  expectContains(validateError(s), {"face 0: vertex index 3 is out of range [0, 3)"});
  s = triangleScene();
  s.faces[0].vertices = {0, 1};
  expectContains(validateError(s), {"face 0: has 2 vertices"});
  s = triangleScene();
  s.faces[0].material = 1;
  expectContains(validateError(s), {"material index 1 is out of range [0, 1)"});
  s = triangleScene();
  s.materials[0].reflectance.b = 1.0;
  expectContains(validateError(s), {"material 'm' (index 0): reflectance (Kd) channel b = 1 is outside [0,1)"});
  s = triangleScene();
  s.materials[0].emission.r = -0.5;
  expectContains(validateError(s), {"material 'm' (index 0): emission (Ke) channel r = -0.5 is negative"});
  s = triangleScene();
  s.camera = rg::Camera{};
  s.camera->fovyDeg = 200;
  expectContains(validateError(s), {"camera: fovy 200 must be in (0,180)"});
  s = triangleScene();
  s.faces.clear();
  expectContains(validateError(s), {"scene: empty scene: no faces"});
}

}  // namespace

// A face of any vertex count is read (the OBJ is parsed once, by the strict parser; there is no
// 255-vertex limit) and meshed: a regular 2000-gon of circumradius r keeps its exact area
// (n/2) r^2 sin(2 pi / n) through the constrained Delaunay triangulation.
TEST(SceneIO, PolygonWithThousandsOfVertices) {
  TempDir d;
  const int n = 2000;
  const double r = 2.5;
  std::string obj = "# radgather-camera eye 0 0 5 target 0 0 0 up 0 1 0 fovy 60\n";
  for (int i = 0; i < n; ++i) {
    const double a = 2 * rg::kPi * i / n;
    char buf[96];
    std::snprintf(buf, sizeof buf, "v %.17g %.17g 0\n", r * std::cos(a), r * std::sin(a));
    obj += buf;
  }
  obj += "f";
  for (int i = 1; i <= n; ++i) obj += " " + std::to_string(i);
  obj += "\n";
  rg::Scene s = rg::loadObj(d.write("disc.obj", obj));
  ASSERT_EQ(s.faces.size(), 1u);
  EXPECT_EQ(s.faces[0].vertices.size(), size_t(n));
  rg::PatchMesh m = rg::meshScene(s);
  const double exact = 0.5 * n * r * r * std::sin(2 * rg::kPi / n);
  EXPECT_NEAR(m.totalArea(), exact, 1e-12 * exact);
  EXPECT_EQ(m.report.droppedDegenerate + m.report.droppedSelfIntersecting, 0);
  EXPECT_GE(m.patches.size(), size_t(n - 2) / 2);  // triangles and merged quads
}

// One entry point picks the reader by extension; an unknown one is an input error naming the
// formats, and the extension's case does not matter.
TEST(SceneIO, LoadSceneDispatchesByExtension) {
  TempDir d;
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  EXPECT_EQ(rg::loadScene(d.write("t.OBJ", tri)).faces.size(), 1u);
  for (const char* name : {"t.ply", "t"}) {
    try {
      rg::loadScene(d.write(name, tri));
      ADD_FAILURE() << name << " was accepted";
    } catch (const rg::Error& e) {
      EXPECT_EQ(e.kind(), rg::ErrorKind::Input);
      expectContains(e.what(), {"unknown scene format", ".obj"});
    }
  }
}

// Coordinates whose areas would overflow are refused where they are written, and said so (not
// "degenerate (zero area)" after an overflow); the largest accepted magnitude still loads.
TEST(SceneIOErrors, CoordinatesTooLarge) {
  TempDir d;
  const std::string big = d.write("big.obj", "v 1e308 0 0\nv 0 1e308 0\nv -1e308 -1e308 0\nf 1 2 3\n");
  expectContains(loadError(big), {"big.obj:1:", "too large", "1e60"});
  const std::string ok = d.write("ok.obj", "v 1e59 0 0\nv 0 1e59 0\nv 0 0 1e59\nf 1 2 3\n");
  rg::Scene s = rg::loadObj(ok);
  EXPECT_EQ(s.faces.size(), 1u);
  EXPECT_GT(rg::meshScene(s).totalArea(), 0.0);  // finite and positive
}

// A binary file is an error whose message is printable ASCII and short: its bytes are escaped
// (\xHH) and long tokens cut, never echoed to the terminal.
TEST(SceneIOErrors, RandomBytesGiveAPrintableMessage) {
  TempDir d;
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 20; ++trial) {
    std::string bytes(4096, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xff);
    const std::string msg = loadError(d.write("rand" + std::to_string(trial) + ".obj", bytes));
    ASSERT_FALSE(msg.empty()) << trial;
    for (char c : msg) ASSERT_TRUE(c >= 0x20 && c < 0x7f) << trial << ": byte " << int(static_cast<unsigned char>(c));
    EXPECT_LT(msg.size(), 400u) << msg;
  }
}
