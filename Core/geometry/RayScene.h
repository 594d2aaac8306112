#pragma once
// Embree scene over all patches, with closest-hit and occlusion queries in double at the
// interface. The scene is translated to its bounding-box centre before it goes to Embree
// (float), and every ray offset is proportional to the scene size, so self-intersection is
// avoided at any scale and position. Callers count their rays (no shared counter on the hot
// path: an atomic increment per ray costs more than the ray on 2 threads).
#include "geometry/Geometry.h"
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

namespace rg {

class RayScene {
public:
  /// Each polygon becomes one (triangle) or two (quad) Embree triangles; hits report the
  /// polygon index.
  explicit RayScene(const std::vector<Polygon>& polygons);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  struct Hit {
    int prim = -1;   ///< polygon index, -1 for a miss
    double t = 0;    ///< distance along the (unit) direction
    Vec3 p{0.0};     ///< hit point
  };

  /// Closest hit along a unit direction d from o, for t in (0, tmax).
  Hit intersect(const Vec3& o, const Vec3& d, double tmax = HUGE_VAL) const;
  /// Is anything hit along the unit direction d from o for t in (0, tmax)?
  bool occluded(const Vec3& o, const Vec3& d, double tmax) const;

  /// Shadow ray between surface points x (normal nx) and y (normal ny): both ends are moved
  /// off their surfaces by offset() along the normals, towards each other.
  bool visible(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny) const;

  /// The shadow segment visible() tests: origin o, unit direction d and length tmax. Returns
  /// false when the two points are closer than the offsets (then they count as visible).
  bool shadowSegment(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, Vec3& o, Vec3& d,
                     double& tmax) const;
  /// Up to 16 occlusion queries at once (an Embree ray packet: much faster than 16 single
  /// queries when the rays share an origin, as the gather samples of one hit point do).
  /// blocked[i] is set for each i < n.
  void occluded16(const Vec3* o, const Vec3* d, const double* tmax, int n, bool* blocked) const;
  /// A ray leaving surface point x (normal n) in direction d: its offset origin.
  Vec3 spawn(const Vec3& x, const Vec3& n, const Vec3& d) const {
    return x + (glm::dot(d, n) >= 0 ? offset_ : -offset_) * n;
  }

  double offset() const { return offset_; }
  const Bounds& bounds() const { return bounds_; }
  /// The underlying RTCScene (for benchmarks that call Embree directly), in centred
  /// coordinates: subtract centre() from ray origins.
  void* embreeScene() const;
  const Vec3& centre() const { return centre_; }

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  Bounds bounds_;
  Vec3 centre_{0.0};
  double offset_ = 0;
};

} // namespace rg
