#pragma once
// The radiosity solution's file schema, defined once here (its array and block names in
// io/SolutionSchema.h): a VTK multiblock file (.vtm) that
// names two XML PolyData files beside it, written and read without VTK:
//   <stem>_hierarchy.vtp  every element (polygon cells, element order): cell data ElementId,
//                         Parent, FirstChild, Level, PatchId, SourceFace, Normals, Area,
//                         Reflectance, Emission, Radiance, Irradiance, Radiosity (= pi Radiance)
//   <stem>_links.vtp      one line cell per link, receiver centroid -> source centroid: cell
//                         data FormFactor, FormFactorSpread, Visibility, VisClass, Rays,
//                         Receiver, Source
// and, with a camera, field data CameraEye, CameraTarget, CameraUp, CameraFovY in the hierarchy
// (as vtkRGSceneReader's output). These are the arrays of vtkRGRadiosity's output ports 2 and 1, so ParaView and vtkRGGather
// read the files too. The values go in each file's raw appended block (VTK's format="appended",
// encoding="raw": binary, little-endian, each array after a UInt64 byte count), which VTK and
// ParaView read as any .vtp; SolutionFormat::Ascii writes them inline with 17 significant digits
// instead. Either way a solution read back is bit for bit the one written, and so is its gathered
// image (the links' endpoints, for drawing only, are single precision). The reader takes both, and
// reads a binary links file one array at a time.
#include "radiosity/Solution.h"
#include "scene/Scene.h"
#include <optional>
#include <memory>
#include <string>

namespace rg {

enum class SolutionFormat { Binary, Ascii };

/// Writes path (.vtm) and its two .vtp files. Throws rg::Error (I/O) if they cannot be written.
void writeSolution(const std::string& path, const RadiositySolution& solution,
                   const std::optional<Camera>& camera = std::nullopt, SolutionFormat format = SolutionFormat::Binary);

/// A solution read back, with the patch mesh it refers to (patches: the level-0 elements,
/// materials interned from their reflectance and emission).
struct LoadedSolution {
  std::unique_ptr<PatchMesh> mesh;
  std::unique_ptr<RadiositySolution> solution;
  std::optional<Camera> camera;  ///< the scene's camera, if it was written
};
/// Reads what writeSolution wrote. Throws rg::Error: I/O if a file cannot be read, input if its
/// content is not a valid solution.
LoadedSolution readSolution(const std::string& path);

/// Builds the patch mesh of a restored solution from its level-0 elements (which come first, in
/// patch order), interning one material per distinct (reflectance, emission). Shared by the
/// file reader and the VTK filters. Throws rg::Error (input).
PatchMesh meshOfElements(const std::vector<Element>& elements, const std::vector<int>& sourceFace);

} // namespace rg
