#include "radiosity/Shaft.h"
#include <algorithm>
#include <cmath>
#include <numeric>

namespace rg {

namespace {
constexpr int kLeafSize = 4;
constexpr int kMaxPoints = 8, kMaxPlanes = 56;  // C(8, 3)

bool disjoint(const Bounds& a, const Bounds& b, double tol) {
  return a.lo.x > b.hi.x + tol || a.hi.x < b.lo.x - tol || a.lo.y > b.hi.y + tol ||
         a.hi.y < b.lo.y - tol || a.lo.z > b.hi.z + tol || a.hi.z < b.lo.z - tol;
}
}  // namespace

ShaftTester::ShaftTester(const std::vector<Polygon>& patches) : patches_(patches) {
  Bounds all;
  boxes_.reserve(patches.size());
  normals_.reserve(patches.size());
  std::vector<Vec3> centre;
  centre.reserve(patches.size());
  for (const auto& p : patches) {
    Bounds b;
    for (int k = 0; k < p.n; ++k) { b.extend(p.v[k]); all.extend(p.v[k]); }
    boxes_.push_back(b);
    normals_.push_back(p.normal());
    centre.push_back(b.empty() ? Vec3(0.0) : 0.5 * (b.lo + b.hi));
  }
  tol_ = 1e-9 * std::max(all.diagonal(), 1e-300);
  order_.resize(patches.size());
  std::iota(order_.begin(), order_.end(), 0);
  if (!patches.empty()) {
    nodes_.reserve(2 * patches.size() / kLeafSize + 2);
    build(centre, 0, static_cast<int>(patches.size()));
  }
}

int ShaftTester::build(std::vector<Vec3>& centre, int first, int count) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  Bounds box, cb;
  for (int i = first; i < first + count; ++i) {
    const Bounds& b = boxes_[size_t(order_[size_t(i)])];
    if (!b.empty()) { box.extend(b.lo); box.extend(b.hi); }
    cb.extend(centre[size_t(order_[size_t(i)])]);
  }
  nodes_[size_t(id)].box = box;
  if (count <= kLeafSize) {
    nodes_[size_t(id)].first = first;
    nodes_[size_t(id)].count = count;
    return id;
  }
  // Median split of the box centres along the longest axis of their bounds (ties by index).
  const Vec3 ext = cb.hi - cb.lo;
  const int axis = ext.x >= ext.y && ext.x >= ext.z ? 0 : (ext.y >= ext.z ? 1 : 2);
  const int half = count / 2;
  auto begin = order_.begin() + first;
  std::nth_element(begin, begin + half, begin + count, [&](int a, int b) {
    const double ca = centre[size_t(a)][axis], cbv = centre[size_t(b)][axis];
    return ca < cbv || (ca == cbv && a < b);
  });
  build(centre, first, half);
  const int right = build(centre, first + half, count - half);
  nodes_[size_t(id)].right = right;
  return id;
}

bool ShaftTester::meets(size_t q, const Vec3* P, int n, const Vec3* pn, const double* pd, int np) const {
  const Polygon& Q = patches_[q];
  for (int p = 0; p < np; ++p) {
    bool allOut = true;
    for (int k = 0; k < Q.n && allOut; ++k) allOut = glm::dot(pn[p], Q.v[k]) - pd[p] >= -tol_;
    if (allOut) return false;
  }
  // The patch's own plane: the hull entirely on one side of it (touching allowed).
  const Vec3& qn = normals_[q];
  const double qd = glm::dot(qn, Q.v[0]);
  bool pos = false, neg = false;
  for (int i = 0; i < n; ++i) {
    double s = glm::dot(qn, P[i]) - qd;
    if (s > tol_) pos = true;
    if (s < -tol_) neg = true;
  }
  return pos && neg;
}

bool ShaftTester::clear(const Polygon& a, int pa, const Polygon& b, int pb) const {
  Vec3 P[kMaxPoints];
  int n = 0;
  for (int k = 0; k < a.n; ++k) P[n++] = a.v[k];
  for (int k = 0; k < b.n; ++k) P[n++] = b.v[k];
  Bounds hb;
  for (int i = 0; i < n; ++i) hb.extend(P[i]);
  // Supporting planes of the hull: through every triple of points with all points on one side.
  Vec3 pn[kMaxPlanes];
  double pd[kMaxPlanes];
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
        pn[np] = nn;
        pd[np++] = d;
      }
  if (nodes_.empty()) return true;
  int stack[64];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[size_t(stack[--top])];
    if (node.box.empty() || disjoint(node.box, hb, tol_)) continue;
    // The box wholly outside a hull plane: its nearest corner to the hull is still outside, so
    // every vertex of every patch in it is, and the per-patch test would clear each of them
    // (half the tolerance here, so that rounding in the corner cannot skip a patch it keeps).
    const Vec3 c = 0.5 * (node.box.lo + node.box.hi), h = 0.5 * (node.box.hi - node.box.lo);
    bool outside = false;
    for (int p = 0; p < np && !outside; ++p)
      outside = glm::dot(pn[p], c) - pd[p] - glm::dot(glm::abs(pn[p]), h) >= -0.5 * tol_;
    if (outside) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int q = order_[size_t(i)];
        if (q == pa || q == pb) continue;
        if (boxes_[size_t(q)].empty() || disjoint(boxes_[size_t(q)], hb, tol_)) continue;
        if (meets(size_t(q), P, n, pn, pd, np)) return false;
      }
      continue;
    }
    const int self = static_cast<int>(&node - nodes_.data());
    stack[top++] = node.right;
    stack[top++] = self + 1;
  }
  return true;
}

} // namespace rg
