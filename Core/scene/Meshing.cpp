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
#include <list>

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

class Mesher {
public:
  Mesher(const Scene& s, const MeshOptions& o) : scene_(s), opt_(o) {
    Bounds b = s.bounds();
    scale_ = std::max(b.diagonal(), 1e-300);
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
    const double h = opt_.maxEdge;
    if (!(h > 0)) { emit(poly, face); return; }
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
          emit(q, face);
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
          emit(t, face);
          if (i + j + 1 < k) {
            Polygon u;
            u.n = 3;
            u.v[0] = at(i + 1, j); u.v[1] = at(i + 1, j + 1); u.v[2] = at(i, j + 1);
            emit(u, face);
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
      for (int k = 0; k < 3; ++k) tri.v[k] = p[fh->vertex(k)->info()];
      // CGAL faces are counter-clockwise in the (t,b) plane, i.e. around n.
      refineAndEmit(tri, fi);
    }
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
