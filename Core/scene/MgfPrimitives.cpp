#include "scene/MgfPrimitives.h"

#include <algorithm>
#include <cmath>

namespace rg {

void LocalMesh::reverse() {
  for (auto& f : faces) std::reverse(f.begin(), f.end());
}

void axesAround(const Vec3& w, Vec3& u, Vec3& v) {
  Vec3 t, b;
  makeFrame(w, t, b);
  u = t;
  v = glm::cross(w, u);
}

namespace {
Vec3 circle(const Vec3& u, const Vec3& v, int k, int segments) {
  const double phi = 2.0 * kPi * k / segments;
  return std::cos(phi) * u + std::sin(phi) * v;
}
}  // namespace

LocalMesh tessellateSphere(const Vec3& c, double r, int segments) {
  const double R = std::fabs(r);
  const int n = segments, bands = segments / 2;
  LocalMesh m;
  auto idx = [&](int j, int k) {  // ring j (0: north pole, bands: south pole), point k
    if (j == 0) return 0;
    if (j == bands) return 1 + (bands - 1) * n;
    return 1 + (j - 1) * n + (k % n);
  };
  m.points.push_back(c + Vec3(0, 0, R));
  for (int j = 1; j < bands; ++j) {
    const double theta = kPi * j / bands;
    for (int k = 0; k < n; ++k)
      m.points.push_back(c + R * (std::sin(theta) * circle(Vec3(1, 0, 0), Vec3(0, 1, 0), k, n) +
                                  std::cos(theta) * Vec3(0, 0, 1)));
  }
  m.points.push_back(c - Vec3(0, 0, R));
  for (int j = 0; j < bands; ++j)
    for (int k = 0; k < n; ++k) m.faces.push_back({idx(j, k), idx(j + 1, k), idx(j + 1, k + 1), idx(j, k + 1)});
  if (r < 0) m.reverse();
  return m;
}

LocalMesh tessellateFrustum(const Vec3& p1, double r1, const Vec3& p2, double r2, const Vec3& u, const Vec3& v,
                            int segments) {
  LocalMesh m;
  const int n = segments;
  auto ringOf = [&](const Vec3& p, double r) {
    const int first = static_cast<int>(m.points.size());
    if (r == 0.0) {
      m.points.push_back(p);
      return std::vector<int>(size_t(n), first);
    }
    std::vector<int> ids;
    for (int k = 0; k < n; ++k) {
      ids.push_back(first + k);
      m.points.push_back(p + std::fabs(r) * circle(u, v, k, n));
    }
    return ids;
  };
  const std::vector<int> a = ringOf(p1, r1), b = ringOf(p2, r2);
  for (int k = 0; k < n; ++k) m.faces.push_back({a[k], a[(k + 1) % n], b[(k + 1) % n], b[k]});
  if (r1 < 0.0 || r2 < 0.0) m.reverse();
  return m;
}

LocalMesh tessellateRing(const Vec3& c, const Vec3& u, const Vec3& v, double rmin, double rmax, int segments) {
  LocalMesh m;
  const int n = segments;
  for (int k = 0; k < n; ++k) m.points.push_back(c + rmax * circle(u, v, k, n));
  if (rmin == 0.0) {
    m.points.push_back(c);
    for (int k = 0; k < n; ++k) m.faces.push_back({n, k, (k + 1) % n});
  } else {
    for (int k = 0; k < n; ++k) m.points.push_back(c + rmin * circle(u, v, k, n));
    for (int k = 0; k < n; ++k) m.faces.push_back({n + k, k, (k + 1) % n, n + (k + 1) % n});
  }
  return m;
}

LocalMesh tessellateTorus(const Vec3& c, const Vec3& w, const Vec3& u, const Vec3& v, double rmin, double rmax,
                          bool inward, int segments) {
  const double big = 0.5 * (std::fabs(rmin) + std::fabs(rmax)), small = 0.5 * (std::fabs(rmax) - std::fabs(rmin));
  LocalMesh m;
  const int n = segments;
  for (int j = 0; j < n; ++j) {
    const double psi = 2.0 * kPi * j / n;
    for (int k = 0; k < n; ++k)
      m.points.push_back(c + (big + small * std::cos(psi)) * circle(u, v, k, n) + small * std::sin(psi) * w);
  }
  auto idx = [&](int j, int k) { return (j % n) * n + (k % n); };
  for (int j = 0; j < n; ++j)
    for (int k = 0; k < n; ++k) m.faces.push_back({idx(j, k), idx(j, k + 1), idx(j + 1, k + 1), idx(j + 1, k)});
  if (inward) m.reverse();
  return m;
}

}  // namespace rg
