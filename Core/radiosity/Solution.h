#pragma once
// The radiosity solution as its own type: the element hierarchy (a quadtree per patch, the
// patches first, in mesh order), the links stored per receiver (CSR), the patch mesh they
// belong to and its ray scene. RadiositySolver builds one; RadiositySolution::restore builds
// one from saved elements and links (the VTK pipeline, files) without a solver. The final
// gather takes a solution, not a solver.
#include "geometry/Geometry.h"
#include "scene/Meshing.h"
#include <cstdint>
#include <glm/vec2.hpp>
#include <memory>
#include <utility>
#include <vector>

namespace rg {

class RayScene;

enum class VisClass : uint8_t { Full = 0, Partial = 1, Occluded = 2 };
const char* visClassName(VisClass c);

struct Element {
  Polygon poly;
  Vec3 normal{0.0};
  double area = 0;
  int patch = -1;      ///< patch it belongs to
  int parent = -1;     ///< -1 for a patch (level 0)
  int firstChild = -1; ///< 4 children at firstChild..firstChild+3, or -1 for a leaf
  int level = 0;
  RGB rho;             ///< reflectance
  RGB Le;              ///< emitted radiance
  RGB L;               ///< radiance of the current solution (leaf: own; inner: area average)
  RGB Lin;             ///< irradiance gathered over this element's own links, /pi (radiance units)
  bool isLeaf() const { return firstChild < 0; }
};

/// A link carries light from `source` to `receiver`:  Lin_receiver += F * vis * L_source,
/// where F = F(receiver -> source) is the unoccluded form factor.
struct Link {
  int32_t receiver = -1;
  int32_t source = -1;
  double F = 0;        ///< unoccluded form factor receiver -> source
  float Fspread = 0;   ///< max - min of the point form factor over the receiver's quadrature points
  float vis = 0;       ///< visibility estimate in [0,1] (geometry-weighted fraction of rays)
  VisClass cls = VisClass::Occluded;
  uint8_t rays = 0;    ///< shadow rays cast for it (0 if the class was inherited)
  double transport() const { return F * double(vis); }
};

class RadiositySolution {
public:
  /// A solution from saved elements and links: the first mesh.patches.size() elements must
  /// be the patches, in order; parent/child indices must form the quadtrees; link endpoints
  /// must be valid element indices; values finite. Builds the per-receiver index and the ray
  /// scene of the mesh, which must outlive the solution. Throws rg::Error (input) otherwise.
  static RadiositySolution restore(const PatchMesh& mesh, std::vector<Element> elements, std::vector<Link> links);

  const std::vector<Element>& elements() const { return elements_; }
  const std::vector<Link>& links() const { return links_; }
  /// Links whose receiver is element e.
  std::pair<const Link*, const Link*> linksOf(int e) const {
    return {links_.data() + linkOffset_[e], links_.data() + linkOffset_[e + 1]};
  }
  const RayScene& rayScene() const { return *rays_; }
  const PatchMesh& mesh() const { return *mesh_; }
  int patches() const { return static_cast<int>(mesh_->patches.size()); }
  int patchSourceFace(int patch) const { return mesh_->patches[patch].sourceFace; }
  /// Leaf element under element e that contains point y (y in e's plane): from the patch's
  /// parameters of y, down the children in the order the solver subdivides them, O(1) a level.
  int locateLeaf(int e, const Vec3& y) const;

private:
  friend class RadiositySolver;
  explicit RadiositySolution(const PatchMesh& mesh);
  void buildIndex();  ///< sorts the links by receiver (stable) and builds linkOffset_
  void buildFrames();  ///< the patches' 2D frames for locateLeaf (the patches must exist)
  // Parameters of y in patch p: barycentric (b1, b2) for a triangle, bilinear (u, v) for a
  // quad (Newton's method in the patch's plane from its precomputed 2D corners; one step for a
  // parallelogram).
  struct PatchFrame {
    Vec3 o, t, b;
    glm::dvec2 q1, q2, q3;
    double det = 0;  // triangles and parallelograms: the 2x2 determinant of (q1, q3 or q2)
    bool tri = false, parallelogram = false;
  };
  void patchParams(int patch, const Vec3& y, double& a, double& b) const;

  const PatchMesh* mesh_;
  std::shared_ptr<const RayScene> rays_;
  std::vector<Element> elements_;
  std::vector<Link> links_;
  std::vector<int> linkOffset_;
  std::vector<PatchFrame> frames_;
};

/// Inverse of the bilinear map (u,v) -> u(1-v) q1 + uv q2 + (1-u)v q3 (q0 at the origin) at X,
/// by Newton's method from the centre.
void inverseBilinear(const glm::dvec2& q1, const glm::dvec2& q2, const glm::dvec2& q3, const glm::dvec2& X,
                     double& u, double& v);

/// The ray scene of a mesh's patches (one Embree scene; see geometry/RayScene.h).
std::shared_ptr<const RayScene> makeRayScene(const PatchMesh& mesh);

} // namespace rg
