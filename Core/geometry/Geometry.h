#pragma once
// Geometry primitives of the RadGather Core. All geometry is double precision:
// form factors and solid angles cancel badly in float.
#include <glm/vec3.hpp>
#include <glm/geometric.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace rg {

using Vec3 = glm::dvec3;

/// pi, the one definition of the Core (the same double as M_PI).
inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;

/// RGB triple (radiance, radiosity, reflectance...), double precision.
struct RGB {
  double r = 0, g = 0, b = 0;
  RGB() = default;
  constexpr RGB(double r_, double g_, double b_) : r(r_), g(g_), b(b_) {}
  explicit constexpr RGB(double v) : r(v), g(v), b(v) {}
  double& operator[](int i) { return i == 0 ? r : (i == 1 ? g : b); }
  double operator[](int i) const { return i == 0 ? r : (i == 1 ? g : b); }
  RGB operator+(const RGB& o) const { return {r + o.r, g + o.g, b + o.b}; }
  RGB operator-(const RGB& o) const { return {r - o.r, g - o.g, b - o.b}; }
  RGB operator*(const RGB& o) const { return {r * o.r, g * o.g, b * o.b}; }
  RGB operator*(double s) const { return {r * s, g * s, b * s}; }
  RGB operator/(double s) const { return {r / s, g / s, b / s}; }
  RGB& operator+=(const RGB& o) { r += o.r; g += o.g; b += o.b; return *this; }
  RGB& operator*=(double s) { r *= s; g *= s; b *= s; return *this; }
  double sum() const { return r + g + b; }
  double maxc() const { return std::fmax(r, std::fmax(g, b)); }
  bool isBlack() const { return r == 0 && g == 0 && b == 0; }
};
inline RGB operator*(double s, const RGB& c) { return c * s; }

/// A planar convex polygon with 3 or 4 vertices, counter-clockwise seen from the side
/// its normal points to (the side it emits and reflects into).
struct Polygon {
  int n = 0;                 ///< 3 or 4
  std::array<Vec3, 4> v{};   ///< vertices
  int size() const { return n; }
  Vec3 normal() const;       ///< unit normal (Newell's method)
  double area() const;
  Vec3 centroid() const;     ///< area centroid
  /// The largest squared distance from c to a vertex (the squared radius of the smallest sphere
  /// about c that holds the polygon).
  double radius2About(const Vec3& c) const {
    double r2 = 0;
    for (int k = 0; k < n; ++k) r2 = std::max(r2, glm::dot(v[size_t(k)] - c, v[size_t(k)] - c));
    return r2;
  }
  /// Map (s,t) in [0,1)^2 to a point, uniform in area (triangles: square-to-triangle;
  /// convex quads: split into two triangles chosen by area).
  Vec3 sampleUniform(double s, double t) const;
  /// The same with the probability of the first triangle (v0 v1 v2) of a quad precomputed
  /// (area(v0,v1,v2) / area()); for triangles it is ignored.
  Vec3 sampleUniform(double s, double t, double firstTriangle) const;
};

inline Vec3 Polygon::normal() const {
  Vec3 nn(0.0);
  for (int i = 0; i < n; ++i) {
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % n];
    nn.x += (a.y - b.y) * (a.z + b.z);
    nn.y += (a.z - b.z) * (a.x + b.x);
    nn.z += (a.x - b.x) * (a.y + b.y);
  }
  double l = glm::length(nn);
  return l > 0 ? nn / l : Vec3(0.0);
}

inline double triArea(const Vec3& a, const Vec3& b, const Vec3& c) {
  return 0.5 * glm::length(glm::cross(b - a, c - a));
}

inline double Polygon::area() const {
  if (n == 3) return triArea(v[0], v[1], v[2]);
  return triArea(v[0], v[1], v[2]) + triArea(v[0], v[2], v[3]);
}

inline Vec3 Polygon::centroid() const {
  if (n == 3) return (v[0] + v[1] + v[2]) / 3.0;
  double a1 = triArea(v[0], v[1], v[2]), a2 = triArea(v[0], v[2], v[3]);
  Vec3 c1 = (v[0] + v[1] + v[2]) / 3.0, c2 = (v[0] + v[2] + v[3]) / 3.0;
  double a = a1 + a2;
  return a > 0 ? (a1 * c1 + a2 * c2) / a : (v[0] + v[1] + v[2] + v[3]) / 4.0;
}

inline Vec3 sampleTriangle(const Vec3& a, const Vec3& b, const Vec3& c, double s, double t) {
  // Uniform in area (square root parameterisation, pbrt's SampleUniformTriangle).
  double su = std::sqrt(s);
  double b0 = 1.0 - su, b1 = t * su;
  return b0 * a + b1 * b + (1.0 - b0 - b1) * c;
}

inline Vec3 Polygon::sampleUniform(double s, double t, double p1) const {
  if (n == 3) return sampleTriangle(v[0], v[1], v[2], s, t);
  if (s < p1) return sampleTriangle(v[0], v[1], v[2], s / p1, t);
  return sampleTriangle(v[0], v[2], v[3], (s - p1) / (1.0 - p1), t);
}

inline Vec3 Polygon::sampleUniform(double s, double t) const {
  if (n == 3) return sampleTriangle(v[0], v[1], v[2], s, t);
  double a1 = triArea(v[0], v[1], v[2]), a2 = triArea(v[0], v[2], v[3]);
  return sampleUniform(s, t, a1 / (a1 + a2));
}

/// Axis-aligned bounding box.
struct Bounds {
  Vec3 lo{HUGE_VAL}, hi{-HUGE_VAL};
  void extend(const Vec3& p) { lo = glm::min(lo, p); hi = glm::max(hi, p); }
  bool empty() const { return !(lo.x <= hi.x); }
  double diagonal() const { return empty() ? 0.0 : glm::length(hi - lo); }
  double maxAbs() const {
    if (empty()) return 0.0;
    Vec3 m = glm::max(glm::abs(lo), glm::abs(hi));
    return std::fmax(m.x, std::fmax(m.y, m.z));
  }
};

/// Orthonormal frame around a unit normal (Duff et al. 2017, branchless).
inline void makeFrame(const Vec3& n, Vec3& t, Vec3& b) {
  double sign = std::copysign(1.0, n.z);
  double a = -1.0 / (sign + n.z);
  double bb = n.x * n.y * a;
  t = Vec3(1.0 + sign * n.x * n.x * a, sign * bb, -sign * n.x);
  b = Vec3(bb, sign + n.y * n.y * a, -n.y);
}

} // namespace rg
