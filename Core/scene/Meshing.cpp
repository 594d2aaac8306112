// Patch meshing with CGAL. This is the only translation unit that includes CGAL headers
// (they are heavy and the build runs on 2 cores).
#include "scene/Meshing.h"
#include "Error.h"
#include "Options.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>

#include <algorithm>
#include <cmath>
#include <list>
#include <map>
#include <memory>
#include <unordered_map>

namespace rg {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point2 = K::Point_2;
using Polygon2 = CGAL::Polygon_2<K>;

struct FaceInfo { int nesting = -1; bool inDomain() const { return nesting % 2 == 1; } };
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbb = CGAL::Triangulation_face_base_with_info_2<FaceInfo, K>;
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbb>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds, CGAL::Exact_predicates_tag>;

// Newell normal of an arbitrary polygon (not normalised: its length is twice the area of the
// projected polygon).
Vec3 newell(const std::vector<Vec3>& p) {
  Vec3 n(0.0);
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % p.size()];
    n.x += (a.y - b.y) * (a.z + b.z);
    n.y += (a.z - b.z) * (a.x + b.x);
    n.z += (a.x - b.x) * (a.y + b.y);
  }
  return n;
}

// Flood-fill nesting levels from the infinite face (CGAL's polygon-with-holes recipe).
void markDomains(CDT& cdt) {
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f) f->info().nesting = -1;
  std::list<std::pair<CDT::Face_handle, int>> queue;
  queue.push_back({cdt.infinite_face(), 0});
  while (!queue.empty()) {
    auto [start, level] = queue.front();
    queue.pop_front();
    if (start->info().nesting != -1) continue;
    std::list<CDT::Face_handle> stack{start};
    start->info().nesting = level;
    while (!stack.empty()) {
      auto fh = stack.back();
      stack.pop_back();
      for (int i = 0; i < 3; ++i) {
        auto nb = fh->neighbor(i);
        if (nb->info().nesting != -1) continue;
        if (cdt.is_constrained(CDT::Edge(fh, i))) {
          queue.push_back({nb, level + 1});
        } else {
          nb->info().nesting = level;
          stack.push_back(nb);
        }
      }
    }
  }
}

// The edges of all faces, bucketed in a uniform grid over the scene's box, for the contact
// query: the edges near a face's plane.
class EdgeGrid {
public:
  struct Edge { Vec3 a, b; int face; };
  EdgeGrid(const Scene& s, const Bounds& box) : lo_(box.lo) {
    for (size_t fi = 0; fi < s.faces.size(); ++fi) {
      const auto& v = s.faces[fi].vertices;
      for (size_t k = 0; k < v.size(); ++k)
        edges_.push_back({s.vertices[v[k]], s.vertices[v[(k + 1) % v.size()]], int(fi)});
    }
    n_ = std::clamp(int(std::cbrt(double(edges_.size()))), 1, 64);
    const Vec3 ext = box.hi - box.lo;
    // A flat box (all faces in one plane) gets one cell across its thin side.
    for (int a = 0; a < 3; ++a) cell_[a] = ext[a] > 1e-9 * box.diagonal() ? ext[a] / n_ : HUGE_VAL;
    cells_.resize(size_t(n_) * n_ * n_);
    for (size_t i = 0; i < edges_.size(); ++i) {
      Bounds eb;
      eb.extend(edges_[i].a);
      eb.extend(edges_[i].b);
      forCells(eb, [&](size_t c) { cells_[c].push_back(int(i)); });
    }
    stamp_.assign(edges_.size(), -1);
  }
  /// The edges whose cells meet the box (each once), excluding those of face `self`.
  template <class F> void query(const Bounds& box, int self, F&& f) {
    ++query_;
    forCells(box, [&](size_t c) {
      for (int i : cells_[c]) {
        if (stamp_[size_t(i)] == query_ || edges_[size_t(i)].face == self) continue;
        stamp_[size_t(i)] = query_;
        f(edges_[size_t(i)]);
      }
    });
  }

private:
  template <class F> void forCells(const Bounds& b, F&& f) const {
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = index(b.lo[a], a);
      hi[a] = index(b.hi[a], a);
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) f((size_t(z) * n_ + y) * n_ + x);
  }
  int index(double x, int a) const {
    const double f = std::floor((x - lo_[a]) / cell_[a]);
    return f >= 0 ? int(std::min(f, double(n_ - 1))) : 0;
  }
  Vec3 lo_;
  double cell_[3];
  int n_ = 1, query_ = 0;
  std::vector<Edge> edges_;
  std::vector<std::vector<int>> cells_;
  std::vector<int> stamp_;
};

class Mesher {
public:
  Mesher(const Scene& s, const MeshOptions& o) : scene_(s), opt_(o) {
    Bounds b = s.bounds();
    scale_ = std::max(b.diagonal(), 1e-300);
    lo_ = b.lo;
    if (opt_.contactGap > 0 && std::isfinite(scale_) && std::isfinite(b.maxAbs())) {
      grid_ = std::make_unique<EdgeGrid>(s, b);
      faceNormal_.resize(s.faces.size(), Vec3(0.0));
      for (size_t fi = 0; fi < s.faces.size(); ++fi) {
        std::vector<Vec3> p;
        for (int idx : s.faces[fi].vertices) p.push_back(s.vertices[idx]);
        const Vec3 nn = newell(p);
        const double l = glm::length(nn);
        if (l > 0 && std::isfinite(l)) faceNormal_[fi] = nn / l;
      }
    }
  }

  PatchMesh run() {
    out_.materials = scene_.materials;
    out_.report.inputFaces = static_cast<int>(scene_.faces.size());
    for (size_t fi = 0; fi < scene_.faces.size(); ++fi) meshFace(static_cast<int>(fi));
    for (const auto& p : out_.patches)
      for (int k = 0; k < p.poly.n; ++k) out_.bounds.extend(p.poly.v[k]);
    out_.report.patches = static_cast<int>(out_.patches.size());
    if (out_.patches.empty())
      throw Error("empty scene: all " + std::to_string(out_.report.inputFaces) +
                  " faces are degenerate (zero area)");
    return std::move(out_);
  }

private:
  const Scene& scene_;
  MeshOptions opt_;
  double scale_;
  PatchMesh out_;
  std::unique_ptr<EdgeGrid> grid_;
  std::map<std::vector<int64_t>, int> seenFaces_;
  Vec3 lo_{0.0};
  std::vector<Vec3> faceNormal_;  ///< per input face, for the contact query (0 if degenerate)

  // The contact segments of face fi (plane through c with normal n, frame t, b; its projection
  // poly2, its radius `radius`): the edges of other faces with both ends within the contact gap
  // of the plane, of faces that rise in front of it (a vertex more than rounding in front: a
  // block on the floor, not a box under it) steeply (more than 30 degrees from the plane: walls,
  // legs) or parallel (a lamp under the ceiling), projected into the plane and clipped to the
  // polygon's interior. Left out: faces in the same plane (the other pieces of one surface),
  // faces at a shallow angle (the neighbours of a facet of a tessellated sphere), edges along the
  // polygon's boundary (a wall meeting the floor at its edge), and pieces shorter than 2% of the
  // radius, whose footprints hide too little to matter and would only cut slivers into the cells.
  std::vector<std::pair<Point2, Point2>> contacts(int fi, const Vec3& c, const Vec3& n, const Vec3& t,
                                                  const Vec3& b, const Polygon2& poly2,
                                                  const std::vector<Vec3>& p, double radius) const {
    std::vector<std::pair<Point2, Point2>> out;
    if (!grid_) return out;
    const double gap = opt_.contactGap * scale_, tiny = 1e-9 * scale_, shortest = 0.02 * radius;
    Bounds box;
    for (const auto& v : p) box.extend(v);
    box.lo -= Vec3(gap);
    box.hi += Vec3(gap);
    std::vector<double> cutAt;
    std::unordered_map<int, double> riseOf;  // per other face: its farthest vertex in front of the plane
    auto rise = [&](int g) {
      auto [it, fresh] = riseOf.try_emplace(g, -HUGE_VAL);
      if (fresh)
        for (int v : scene_.faces[size_t(g)].vertices)
          it->second = std::max(it->second, glm::dot(scene_.vertices[size_t(v)] - c, n));
      return it->second;
    };
    grid_->query(box, fi, [&](const EdgeGrid::Edge& e) {
      const double cosAngle = std::abs(glm::dot(faceNormal_[size_t(e.face)], n));
      const bool parallel = cosAngle > 1 - 1e-6;
      const Vec3& onFace = scene_.vertices[size_t(scene_.faces[size_t(e.face)].vertices[0])];
      if (cosAngle > 1 - 1e-9 && std::abs(glm::dot(onFace - c, n)) <= tiny) return;  // the same surface
      if (!parallel && cosAngle > 0.866) return;  // shallow: under 30 degrees
      const double da = glm::dot(e.a - c, n), db = glm::dot(e.b - c, n);
      if (!(da >= -tiny && db >= -tiny && da <= gap && db <= gap)) return;
      if (!(rise(e.face) > tiny)) return;  // behind the face, or in its plane
      const Point2 A(glm::dot(e.a - c, t), glm::dot(e.a - c, b)), B(glm::dot(e.b - c, t), glm::dot(e.b - c, b));
      const K::Vector_2 AB = B - A;
      const double len2 = AB.squared_length();
      if (len2 <= tiny * tiny) return;
      // Where the segment meets the outline, as parameters along it; a piece between two of
      // them is inside the polygon if its midpoint is.
      cutAt.assign({0.0, 1.0});
      const K::Segment_2 seg(A, B);
      auto param = [&](const Point2& q) { return std::clamp((q - A) * AB / len2, 0.0, 1.0); };
      for (auto pe = poly2.edges_begin(); pe != poly2.edges_end(); ++pe) {
        const auto x = CGAL::intersection(seg, *pe);
        if (!x) continue;
        if (const Point2* q = boost::get<Point2>(&*x)) cutAt.push_back(param(*q));
        else if (const K::Segment_2* s2 = boost::get<K::Segment_2>(&*x)) {
          cutAt.push_back(param(s2->source()));
          cutAt.push_back(param(s2->target()));
        }
      }
      std::sort(cutAt.begin(), cutAt.end());
      for (size_t k = 0; k + 1 < cutAt.size(); ++k) {
        const double t0 = cutAt[k], t1 = cutAt[k + 1];
        if ((t1 - t0) * (t1 - t0) * len2 <= shortest * shortest) continue;
        if (poly2.bounded_side(A + 0.5 * (t0 + t1) * AB) == CGAL::ON_BOUNDED_SIDE)
          out.push_back({A + t0 * AB, A + t1 * AB});
      }
    });
    return out;
  }

  // A face with the vertices of an earlier one, in the same cyclic order (so facing the same
  // way), is dropped: a scene that holds an object twice (RenderPark's hospital includes its
  // furniture from two files) would otherwise count its light twice, and a receiver's form
  // factors to the pair sum past 1, which makes the radiosity iteration diverge. Vertices are
  // compared on a grid of 1e-9 of the scene's diagonal; the same vertices in reverse order (a
  // two-sided sheet) are kept.
  bool isDuplicate(const std::vector<Vec3>& p, int fi) {
    const double q = 1e-9 * scale_;
    std::vector<int64_t> key;
    key.reserve(3 * p.size());
    // From the box's corner, so that the grid index stays below 1e9 times the box however far
    // the scene lies from the origin.
    for (const Vec3& v : p)
      for (int c = 0; c < 3; ++c) key.push_back(std::llround((v[c] - lo_[c]) / q));
    // Rotate to start at the smallest vertex, so that any starting vertex gives the same key.
    const size_t n = p.size();
    size_t best = 0;
    for (size_t i = 1; i < n; ++i)
      if (std::lexicographical_compare(key.begin() + long(3 * i), key.begin() + long(3 * i + 3),
                                       key.begin() + long(3 * best), key.begin() + long(3 * best + 3)))
        best = i;
    std::rotate(key.begin(), key.begin() + long(3 * best), key.end());
    const auto [it, inserted] = seenFaces_.emplace(std::move(key), fi);
    if (inserted) return false;
    MeshReport& r = out_.report;
    if (r.droppedDuplicate++ == 0) {
      r.firstDuplicate = fi;
      r.firstDuplicateOf = it->second;
    }
    return true;
  }

  // Remove repeated and collinear vertices; lengths are compared relative to the scene size.
  std::vector<Vec3> cleanLoop(const std::vector<Vec3>& in) const {
    const double tol = 1e-12 * scale_;
    std::vector<Vec3> p;
    for (const auto& v : in)
      if (p.empty() || glm::length(v - p.back()) > tol) p.push_back(v);
    while (p.size() > 1 && glm::length(p.front() - p.back()) <= tol) p.pop_back();
    bool changed = true;
    while (changed && p.size() >= 3) {
      changed = false;
      for (size_t i = 0; i < p.size(); ++i) {
        const Vec3& a = p[(i + p.size() - 1) % p.size()];
        const Vec3& b = p[i];
        const Vec3& c = p[(i + 1) % p.size()];
        double cr = glm::length(glm::cross(b - a, c - b));
        if (cr <= 1e-12 * glm::length(b - a) * glm::length(c - b) + 1e-24 * scale_ * scale_) {
          p.erase(p.begin() + static_cast<long>(i));
          changed = true;
          break;
        }
      }
    }
    return p;
  }

  void emit(const Polygon& poly, int face) {
    Patch pt;
    pt.poly = poly;
    pt.normal = poly.normal();
    pt.area = poly.area();
    pt.material = scene_.faces[face].material;
    pt.sourceFace = face;
    if (!(pt.area > 1e-14 * scale_ * scale_)) return;
    if (poly.n == 3) out_.report.triangles++; else out_.report.quads++;
    out_.patches.push_back(pt);
  }

  // Uniform refinement of one planar triangle / convex quad so that no edge exceeds maxEdge.
  void refineAndEmit(const Polygon& poly, int face) {
    split(poly, opt_.maxEdge, [&](const Polygon& q) { emit(q, face); });
  }

  // The pieces of a uniform grid over a planar triangle / convex quad with no edge above h (the
  // polygon itself if h is 0).
  template <class F> static void split(const Polygon& poly, double h, F&& out) {
    if (!(h > 0)) { out(poly); return; }
    auto len = [&](int i, int j) { return glm::length(poly.v[j] - poly.v[i]); };
    if (poly.n == 4) {
      int nu = std::max(1, (int)std::ceil(std::max(len(0, 1), len(3, 2)) / h));
      int nv = std::max(1, (int)std::ceil(std::max(len(1, 2), len(0, 3)) / h));
      auto at = [&](int i, int j) {
        double u = double(i) / nu, v = double(j) / nv;
        return (1 - u) * (1 - v) * poly.v[0] + u * (1 - v) * poly.v[1] + u * v * poly.v[2] +
               (1 - u) * v * poly.v[3];
      };
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nu; ++i) {
          Polygon q;
          q.n = 4;
          q.v = {at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)};
          out(q);
        }
    } else {
      int k = std::max(1, (int)std::ceil(std::max({len(0, 1), len(1, 2), len(2, 0)}) / h));
      auto at = [&](int i, int j) {  // barycentric grid point (i along v0->v1, j along v0->v2)
        return poly.v[0] + (double(i) / k) * (poly.v[1] - poly.v[0]) +
               (double(j) / k) * (poly.v[2] - poly.v[0]);
      };
      for (int j = 0; j < k; ++j)
        for (int i = 0; i + j < k; ++i) {
          Polygon t;
          t.n = 3;
          t.v[0] = at(i, j); t.v[1] = at(i + 1, j); t.v[2] = at(i, j + 1);
          out(t);
          if (i + j + 1 < k) {
            Polygon u;
            u.n = 3;
            u.v[0] = at(i + 1, j); u.v[1] = at(i + 1, j + 1); u.v[2] = at(i, j + 1);
            out(u);
          }
        }
    }
  }

  void meshFace(int fi) {
    const Face& f = scene_.faces[fi];
    std::vector<Vec3> raw;
    raw.reserve(f.vertices.size());
    for (int idx : f.vertices) raw.push_back(scene_.vertices[idx]);
    std::vector<Vec3> p = cleanLoop(raw);
    if (p.size() < 3) { out_.report.droppedDegenerate++; return; }
    if (isDuplicate(p, fi)) return;
    Vec3 nn = newell(p);
    double twiceArea = glm::length(nn);
    if (!(twiceArea > 2e-14 * scale_ * scale_)) { out_.report.droppedDegenerate++; return; }
    Vec3 n = nn / twiceArea;

    // Project to the best-fit plane; measure planarity.
    Vec3 t, b;
    makeFrame(n, t, b);
    Vec3 c(0.0);
    for (const auto& v : p) c += v;
    c /= double(p.size());
    double diam = 0, offPlane = 0;
    Polygon2 poly2;
    for (const auto& v : p) {
      Vec3 d = v - c;
      poly2.push_back(Point2(glm::dot(d, t), glm::dot(d, b)));
      offPlane = std::max(offPlane, std::abs(glm::dot(d, n)));
      diam = std::max(diam, glm::length(d));
    }
    const bool planar = offPlane <= 1e-7 * diam;
    if (!poly2.is_simple()) { out_.report.droppedSelfIntersecting++; return; }
    const bool convex = poly2.is_convex();
    const auto cuts = contacts(fi, c, n, t, b, poly2, p, diam);
    if (!cuts.empty()) { imprint(fi, c, t, b, poly2, p, cuts, diam); return; }

    if (planar && convex && p.size() <= 4) {
      Polygon q;
      q.n = static_cast<int>(p.size());
      for (int k = 0; k < q.n; ++k) q.v[k] = p[k];
      refineAndEmit(q, fi);
      return;
    }
    // Non-convex, non-planar or more than 4 vertices: constrained Delaunay triangulation in
    // the projection plane, keeping the original 3D vertices (no Steiner points: the polygon
    // is simple, so the constraints do not cross).
    out_.report.triangulated++;
    triangulate(p, poly2, [&](const Polygon& tri) { refineAndEmit(tri, fi); });
  }

  // The constrained Delaunay triangulation of a simple polygon (3D vertices p, their projection
  // poly2), its triangles with the original vertices, counter-clockwise around the normal.
  template <class F> static void triangulate(const std::vector<Vec3>& p, const Polygon2& poly2, F&& out) {
    CDT cdt;
    std::vector<CDT::Vertex_handle> vh;
    for (size_t k = 0; k < p.size(); ++k) {
      auto h = cdt.insert(poly2[static_cast<int>(k)]);
      h->info() = static_cast<int>(k);
      vh.push_back(h);
    }
    for (size_t k = 0; k < p.size(); ++k) cdt.insert_constraint(vh[k], vh[(k + 1) % p.size()]);
    markDomains(cdt);
    for (auto fh = cdt.finite_faces_begin(); fh != cdt.finite_faces_end(); ++fh) {
      if (!fh->info().inDomain()) continue;
      Polygon tri;
      tri.n = 3;
      for (int k = 0; k < 3; ++k) tri.v[k] = p[size_t(fh->vertex(k)->info())];
      // CGAL faces are counter-clockwise in the (t,b) plane, i.e. around n.
      out(tri);
    }
  }

  // A face with contact segments. It is first cut into a grid of cells no larger than its
  // shortest cut (between an eighth and a quarter of its size; non-convex faces by their
  // triangulation first), so that no element crosses the face: the constrained triangulation of
  // a cell and the cuts through it fans thin triangles from the cuts' ends, and a triangle as
  // long as the Cornell box's floor, read from beside the short block, was +50% too bright.
  // Each cell the cuts cross is triangulated with them as constraints (which may cross each
  // other: CGAL splits them) and its triangles emitted; the other cells as they are. Bounded
  // work, no iteration: Ruppert-style refinement (CGAL Mesh_2) did not end on tessellated
  // primitives that touch.
  void imprint(int fi, const Vec3& c, const Vec3& t, const Vec3& b, const Polygon2& poly2, const std::vector<Vec3>& p,
               const std::vector<std::pair<Point2, Point2>>& cuts, double radius) {
    out_.report.imprinted++;
    out_.report.contactEdges += static_cast<int>(cuts.size());
    double h = HUGE_VAL;
    for (const auto& [A, B] : cuts) h = std::min(h, std::sqrt(CGAL::squared_distance(A, B)));
    h = std::clamp(h, radius / 4, radius / 2);  // radius: the largest distance from the centroid
    auto to3 = [&](double x, double y) { return c + x * t + y * b; };
    auto to2 = [&](const Vec3& v) { return Point2(glm::dot(v - c, t), glm::dot(v - c, b)); };
    std::vector<Polygon> cells;
    auto addCells = [&](const Polygon& q) { split(q, h, [&](const Polygon& cell) { cells.push_back(cell); }); };
    if (p.size() <= 4 && poly2.is_convex()) {
      Polygon q;
      q.n = static_cast<int>(p.size());
      for (int k = 0; k < q.n; ++k) q.v[k] = to3(poly2[k].x(), poly2[k].y());  // in the plane
      addCells(q);
    } else {
      triangulate(p, poly2, addCells);
    }
    for (const Polygon& cell : cells) {
      Polygon2 c2;
      for (int k = 0; k < cell.n; ++k) c2.push_back(to2(cell.v[k]));
      if (c2.orientation() == CGAL::CLOCKWISE) c2.reverse_orientation();
      std::vector<std::pair<Point2, Point2>> through;
      for (const auto& [A, B] : cuts) clipToConvex(A, B, c2, through);
      if (through.empty()) { refineAndEmit(cell, fi); continue; }
      CDT cdt;
      std::vector<CDT::Vertex_handle> vh;
      for (int k = 0; k < cell.n; ++k) vh.push_back(cdt.insert(c2[k]));
      for (int k = 0; k < cell.n; ++k) cdt.insert_constraint(vh[size_t(k)], vh[size_t((k + 1) % cell.n)]);
      for (const auto& [A, B] : through) cdt.insert_constraint(A, B);
      for (auto fh = cdt.finite_faces_begin(); fh != cdt.finite_faces_end(); ++fh) {
        const Point2 g = CGAL::centroid(fh->vertex(0)->point(), fh->vertex(1)->point(), fh->vertex(2)->point());
        if (c2.bounded_side(g) != CGAL::ON_BOUNDED_SIDE) continue;
        Polygon tri;
        tri.n = 3;
        for (int k = 0; k < 3; ++k) tri.v[k] = to3(fh->vertex(k)->point().x(), fh->vertex(k)->point().y());
        refineAndEmit(tri, fi);
      }
    }
  }

  // The part of segment AB inside the convex counter-clockwise polygon c (Cyrus-Beck), if it has
  // length, appended to out.
  static void clipToConvex(const Point2& A, const Point2& B, const Polygon2& c,
                           std::vector<std::pair<Point2, Point2>>& out) {
    double t0 = 0, t1 = 1;
    const K::Vector_2 d = B - A;
    for (auto e = c.edges_begin(); e != c.edges_end(); ++e) {
      const K::Vector_2 ev = e->target() - e->source();
      const K::Vector_2 inward(-ev.y(), ev.x());
      const double num = inward * (A - e->source()), den = inward * d;
      if (den == 0) {
        if (num <= 0) return;  // parallel, outside or on this edge
        continue;
      }
      const double tt = -num / den;
      if (den > 0) t0 = std::max(t0, tt);
      else t1 = std::min(t1, tt);
      if (!(t0 < t1)) return;
    }
    const double len = std::sqrt(d.squared_length()) * (t1 - t0);
    const CGAL::Bbox_2 bb = c.bbox();
    const double size = std::hypot(bb.xmax() - bb.xmin(), bb.ymax() - bb.ymin());
    if (len > 1e-9 * size) out.push_back({A + t0 * d, A + t1 * d});
  }
};

} // namespace

PatchMesh meshScene(const Scene& scene, const MeshOptions& opt) {
  if (scene.faces.empty()) throw Error("empty scene: no faces");
  validate(opt);  // the option table (Options.h)
  Mesher m(scene, opt);
  return m.run();
}

} // namespace rg
