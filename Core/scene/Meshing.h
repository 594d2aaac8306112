#pragma once
// Patch meshing: input polygons of any shape become planar triangles and convex quads.
#include "geometry/Geometry.h"
#include "scene/Scene.h"
#include <string>
#include <vector>

namespace rg {

struct Patch {
  Polygon poly;       ///< planar triangle or convex quad, CCW around its normal
  Vec3 normal;        ///< unit normal (the emitting / reflecting side)
  double area = 0;
  int material = 0;   ///< index into PatchMesh::materials
  int sourceFace = 0; ///< index of the input face it came from
};

struct MeshOptions {
  /// Longest allowed patch edge in scene units; 0 keeps the input polygons as they are.
  double maxEdge = 0;
  /// Contact imprinting: an edge of another face that lies within this distance of a face's
  /// plane, on its front side (relative to the scene's bounding-box diagonal), is cut into the
  /// face, so that no patch straddles the line where an object rests on it (a block on a floor,
  /// a lamp under a ceiling). A patch that straddles it averages the lit part with the hidden
  /// part under the object, and the final gather reads that average next to the object. 0: off.
  double contactGap = 1e-3;
};

struct MeshReport {
  int inputFaces = 0;
  int droppedDegenerate = 0;   ///< zero-area, collinear or too few distinct vertices
  int droppedSelfIntersecting = 0;
  /// Faces with the same vertices in the same order as an earlier face (dropped), and the first
  /// such pair (input face indices; -1: none).
  int droppedDuplicate = 0;
  int firstDuplicate = -1, firstDuplicateOf = -1;
  int triangulated = 0;        ///< faces split into triangles (non-convex, non-planar, or > 4 vertices)
  int imprinted = 0;           ///< faces cut along the edges of objects resting on them (contactGap)
  int contactEdges = 0;        ///< segments cut into them (the edges, clipped to each face)
  int patches = 0, triangles = 0, quads = 0;
};

/// The warning for the faces dropped as repeats (MeshReport::droppedDuplicate), one text for the
/// command line and the filters; `first` and `firstOf` name the first repeating face and the face
/// it repeats in the caller's terms (an input face and its line, a VTK cell). Empty: none dropped.
inline std::string duplicateFacesWarning(const MeshReport& r, const std::string& first, const std::string& firstOf) {
  if (r.droppedDuplicate == 0) return {};
  return std::to_string(r.droppedDuplicate) +
         " faces repeat an earlier face (the same vertices in the same order) and were dropped; the first, " + first +
         ", repeats " + firstOf + ". An object included twice would count its light twice.";
}

struct PatchMesh {
  std::vector<Patch> patches;
  std::vector<Material> materials;
  MeshReport report;
  Bounds bounds;
  double totalArea() const {
    double a = 0;
    for (const auto& p : patches) a += p.area;
    return a;
  }
};

/// Turn the scene's faces into patches. Throws rg::Error if no valid patch remains.
PatchMesh meshScene(const Scene& scene, const MeshOptions& opt = {});

} // namespace rg
