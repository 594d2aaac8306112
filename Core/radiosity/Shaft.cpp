#include "radiosity/Shaft.h"
#include <algorithm>

namespace rg {

ShaftTester::ShaftTester(const std::vector<Polygon>& patches) : patches_(patches) {
  Bounds all;
  boxes_.reserve(patches.size());
  normals_.reserve(patches.size());
  for (const auto& p : patches) {
    Bounds b;
    for (int k = 0; k < p.n; ++k) { b.extend(p.v[k]); all.extend(p.v[k]); }
    boxes_.push_back(b);
    normals_.push_back(p.normal());
  }
  tol_ = 1e-9 * std::max(all.diagonal(), 1e-300);
}

bool ShaftTester::clear(const Polygon& a, int pa, const Polygon& b, int pb) const {
  Vec3 P[8];
  int n = 0;
  for (int k = 0; k < a.n; ++k) P[n++] = a.v[k];
  for (int k = 0; k < b.n; ++k) P[n++] = b.v[k];
  Bounds hb;
  for (int i = 0; i < n; ++i) hb.extend(P[i]);
  // Supporting planes of the hull: through every triple of points with all points on one side.
  struct Plane { Vec3 n; double d; };
  Plane planes[56];
  int np = 0;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      for (int k = j + 1; k < n; ++k) {
        Vec3 nn = glm::cross(P[j] - P[i], P[k] - P[i]);
        double len = glm::length(nn);
        if (!(len > 1e-300)) continue;
        nn /= len;
        double d = glm::dot(nn, P[i]);
        bool pos = false, neg = false;
        for (int m = 0; m < n; ++m) {
          double s = glm::dot(nn, P[m]) - d;
          if (s > tol_) pos = true;
          if (s < -tol_) neg = true;
        }
        if (pos && neg) continue;
        if (pos) { nn = -nn; d = -d; }  // outward: every hull point has dot(n,p) - d <= tol
        if (!pos && !neg) return true;   // all points coplanar: no volume in between
        planes[np++] = {nn, d};
      }
  for (size_t q = 0; q < patches_.size(); ++q) {
    if (int(q) == pa || int(q) == pb) continue;
    const Bounds& bb = boxes_[q];
    if (bb.lo.x > hb.hi.x + tol_ || bb.hi.x < hb.lo.x - tol_ || bb.lo.y > hb.hi.y + tol_ ||
        bb.hi.y < hb.lo.y - tol_ || bb.lo.z > hb.hi.z + tol_ || bb.hi.z < hb.lo.z - tol_)
      continue;
    const Polygon& Q = patches_[q];
    bool separated = false;
    for (int p = 0; p < np && !separated; ++p) {
      bool allOut = true;
      for (int k = 0; k < Q.n && allOut; ++k) allOut = glm::dot(planes[p].n, Q.v[k]) - planes[p].d >= -tol_;
      separated = allOut;
    }
    if (!separated) {
      // The patch's own plane: the hull entirely on one side of it (touching allowed).
      const Vec3& qn = normals_[q];
      const double qd = glm::dot(qn, Q.v[0]);
      bool pos = false, neg = false;
      for (int i = 0; i < n; ++i) {
        double s = glm::dot(qn, P[i]) - qd;
        if (s > tol_) pos = true;
        if (s < -tol_) neg = true;
      }
      separated = !(pos && neg);
    }
    if (!separated) return false;
  }
  return true;
}

} // namespace rg
