#pragma once
// Small scenes built in memory for the tests.
#include "scene/Scene.h"
#include "Error.h"
#include <chrono>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <gtest/gtest.h>
#include <utility>
#include <filesystem>
#include <initializer_list>
#include <string>

namespace rgtest {

/// A pinhole camera at eye looking at target (fovy: vertical field of view in degrees).
inline rg::Camera lookAt(rg::Vec3 eye, rg::Vec3 target, rg::Vec3 up, double fovyDeg) {
  rg::Camera c;
  c.eye = eye;
  c.target = target;
  c.up = up;
  c.fovyDeg = fovyDeg;
  return c;
}

inline int addMaterial(rg::Scene& s, rg::RGB rho, rg::RGB le, const std::string& name = "") {
  s.materials.push_back({name.empty() ? "m" + std::to_string(s.materials.size()) : name, rho, le});
  return static_cast<int>(s.materials.size()) - 1;
}

inline void addQuad(rg::Scene& s, rg::Vec3 a, rg::Vec3 b, rg::Vec3 c, rg::Vec3 d, int mat,
                    const rg::Vec3* facing = nullptr) {
  // With `facing`, the vertex order is flipped if needed so that the normal points to it.
  if (facing && glm::dot(glm::cross(b - a, c - a), *facing - a) < 0) std::swap(b, d);
  int base = static_cast<int>(s.vertices.size());
  s.vertices.insert(s.vertices.end(), {a, b, c, d});
  s.faces.push_back({{base, base + 1, base + 2, base + 3}, mat, 0});
}

/// Axis-aligned box [o, o+size]^3 with all six faces facing inwards; material per face
/// (order: x=0, x=1, y=0, y=1, z=0, z=1).
inline rg::Scene closedBox(double size, rg::Vec3 o, const int mats[6], rg::Scene s = {}) {
  using rg::Vec3;
  auto P = [&](double x, double y, double z) { return o + size * Vec3(x, y, z); };
  const Vec3 c = P(0.5, 0.5, 0.5);  // every face faces the centre
  addQuad(s, P(0, 0, 0), P(0, 0, 1), P(0, 1, 1), P(0, 1, 0), mats[0], &c);  // x=0
  addQuad(s, P(1, 0, 0), P(1, 1, 0), P(1, 1, 1), P(1, 0, 1), mats[1], &c);  // x=1
  addQuad(s, P(0, 0, 0), P(1, 0, 0), P(1, 0, 1), P(0, 0, 1), mats[2], &c);  // y=0
  addQuad(s, P(0, 1, 0), P(0, 1, 1), P(1, 1, 1), P(1, 1, 0), mats[3], &c);  // y=1
  addQuad(s, P(0, 0, 0), P(0, 1, 0), P(1, 1, 0), P(1, 0, 0), mats[4], &c);  // z=0
  addQuad(s, P(0, 0, 1), P(1, 0, 1), P(1, 1, 1), P(0, 1, 1), mats[5], &c);  // z=1
  return s;
}

inline rg::Scene uniformBox(double rho, double le, double size = 1.0, rg::Vec3 o = rg::Vec3(0.0)) {
  rg::Scene s;
  int m = addMaterial(s, rg::RGB(rho), rg::RGB(le));
  const int mats[6] = {m, m, m, m, m, m};
  return closedBox(size, o, mats, s);
}

/// Axis-aligned box [lo, hi] with its six faces facing outwards, all of material `mat`.
inline void addBox(rg::Scene& s, rg::Vec3 lo, rg::Vec3 hi, int mat) {
  using rg::Vec3;
  auto P = [&](int i, int j, int k) { return Vec3(i ? hi.x : lo.x, j ? hi.y : lo.y, k ? hi.z : lo.z); };
  const Vec3 c = 0.5 * (lo + hi), e = hi - lo;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      Vec3 out = c;  // a point outside the face, for addQuad's orientation
      out[axis] += (side ? 1.0 : -1.0) * e[axis];
      Vec3 q[4];
      for (int k = 0; k < 4; ++k) {
        int idx[3];
        idx[axis] = side;
        idx[(axis + 1) % 3] = (k == 1 || k == 2);
        idx[(axis + 2) % 3] = (k >= 2);
        q[k] = P(idx[0], idx[1], idx[2]);
      }
      addQuad(s, q[0], q[1], q[2], q[3], mat, &out);
    }
}

/// Near-coincident surfaces in a closed box [o, o + size]^3, all of one material (reflectance
/// rho, emission le): a slab 1e-4 size thick, and two plates 0.05 size thick stacked 1e-4 size
/// apart, so that the upper face of the lower plate and the lower face of the upper plate face
/// each other across a 1e-4 gap. The gap's faces span x, z in [0.55, 0.85] x [0.2, 0.8] (size),
/// at y = 0.25 and 0.2501; the slab spans [0.15, 0.45] x [0.2, 0.8] at y in [0.3, 0.3001].
inline rg::Scene nearCoincidentBox(double rho, double le, double size = 1.0, rg::Vec3 o = rg::Vec3(0.0)) {
  rg::Scene s = uniformBox(rho, le, size, o);
  auto P = [&](double x, double y, double z) { return o + size * rg::Vec3(x, y, z); };
  addBox(s, P(0.15, 0.3, 0.2), P(0.45, 0.3001, 0.8), 0);
  addBox(s, P(0.55, 0.2, 0.2), P(0.85, 0.25, 0.8), 0);
  addBox(s, P(0.55, 0.2501, 0.2), P(0.85, 0.3, 0.8), 0);
  return s;
}

inline void expectContains(const std::string& msg, std::initializer_list<std::string> parts) {
  for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
}

/// Message of the rg::Error that load(path) throws ("" and a test failure if none); `what`
/// names the loader in the failure.
template <class Load>
std::string loadErrorOf(Load&& load, const std::string& path, const char* what) {
  try {
    load(path);
  } catch (const rg::Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << what << " threw a non-rg::Error exception: " << e.what();
    return "";
  }
  ADD_FAILURE() << what << "(" << path << ") did not throw";
  return "";
}

inline std::string tempPath(const std::string& name) {
  auto dir = std::filesystem::temp_directory_path() / "radgather-tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

/// A fresh directory under the system temp dir (named after the running test), removed at
/// the end of its scope.
class ScopedTempDir {
public:
  explicit ScopedTempDir(const std::string& prefix = "radgather") {
    std::random_device rd;
    const auto t = std::chrono::steady_clock::now().time_since_epoch().count();
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::ostringstream name;
    name << prefix << "-" << (info ? info->name() : "x") << "-" << t << "-" << rd();
    path_ = std::filesystem::temp_directory_path() / name.str();
    std::filesystem::create_directories(path_);
  }
  ~ScopedTempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScopedTempDir(const ScopedTempDir&) = delete;
  ScopedTempDir& operator=(const ScopedTempDir&) = delete;

  std::string path() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  /// Writes `text` to `name` in this directory and returns the full path.
  std::string write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = path_ / name;
    std::ofstream out(p, std::ios::binary);
    out << text;
    out.close();
    EXPECT_TRUE(out.good()) << "cannot write " << p;
    return p.string();
  }

private:
  std::filesystem::path path_;
};

} // namespace rgtest
