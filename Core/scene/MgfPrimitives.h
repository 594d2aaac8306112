#pragma once
// The tessellation of MGF's curved primitives (sph, cone and cyl, ring, torus) into polygons, in
// the entity's own coordinates (before its xf transform). The MGF reader (MgfReader.cpp)
// checks the entity's arguments and transforms and emits the polygons; what is here is the
// geometry alone. Every face is counter-clockwise seen from the side it faces.
#include "geometry/Geometry.h"

#include <vector>

namespace rg {

/// A polygon mesh of one entity: faces index points.
struct LocalMesh {
  std::vector<Vec3> points;
  std::vector<std::vector<int>> faces;
  void reverse();  ///< every face turned to face the other way
};

/// Unit vectors u, v with (u, v, w) right-handed and orthonormal; w is a unit vector.
void axesAround(const Vec3& w, Vec3& u, Vec3& v);

/// Sphere of centre c and radius |r|: `segments` around the z axis, segments/2 bands from pole
/// to pole, all quads (those at the poles repeat the pole's point, so they are triangles, which
/// the reader emits as such). Facing out for r > 0, in for r < 0. r != 0; segments even and at
/// least 4.
LocalMesh tessellateSphere(const Vec3& c, double r, int segments);

/// Open cone frustum along p1 -> p2 (a unit axis w = (p2 - p1)/|p2 - p1|, its frame u, v), radii
/// |r1| at p1 and |r2| at p2 (0: an apex): `segments` quads around the axis, facing out, or in
/// when a radius is negative.
LocalMesh tessellateFrustum(const Vec3& p1, double r1, const Vec3& p2, double r2, const Vec3& u, const Vec3& v,
                            int segments);

/// Flat ring (annulus, or disc when rmin = 0) about centre c in the plane of u, v, facing u x v:
/// `segments` quads (triangles for a disc). 0 <= rmin < rmax.
LocalMesh tessellateRing(const Vec3& c, const Vec3& u, const Vec3& v, double rmin, double rmax, int segments);

/// Torus about centre c and axis w (frame u, v), tube between |rmin| and |rmax| from the axis:
/// segments x segments quads, facing out, or in when `inward`.
LocalMesh tessellateTorus(const Vec3& c, const Vec3& w, const Vec3& u, const Vec3& v, double rmin, double rmax,
                          bool inward, int segments);

}  // namespace rg
