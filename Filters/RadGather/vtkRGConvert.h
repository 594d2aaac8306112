// Private conversion layer between VTK data and the RadGather Core (rg::). This is the only
// place that knows both; the filters only forward parameters. Every function throws rg::Error
// on data it cannot convert.
#pragma once
#include "gather/Gather.h"
#include "io/Image.h"
#include "scene/Meshing.h"
#include "radiosity/Radiosity.h"
#include "scene/Scene.h"

#include <exception>
#include <functional>
#include <string>
#include <thread>
#include <vector>

class vtkAlgorithm;
class vtkFieldData;
class vtkImageData;
class vtkInformation;
class vtkPolyData;

namespace rgvtk {

// ---- scene (reader, mesher) -------------------------------------------------------------
/// Scene -> polygons with cell arrays Reflectance, Emission, MaterialId; field data
/// MaterialNames and, when the scene has one, the camera (see writeCamera).
void sceneToPolyData(const rg::Scene& s, vtkPolyData* out);

/// Polygons of `in` -> scene. Materials come from the cell arrays Reflectance / Emission when
/// `useArrays` and present (3 components each), else from the defaults. `cellIds` receives the
/// input cell id of every scene face. Vertex, line and strip cells are skipped and counted.
rg::Scene polyDataToScene(vtkPolyData* in, bool useArrays, const double defRho[3],
                          const double defLe[3], std::vector<long long>& cellIds, int& skipped);

/// Camera <-> field arrays CameraEye, CameraTarget, CameraUp (3) and CameraFovY (1).
void writeCamera(const rg::Camera& c, vtkFieldData* fd);
bool readCamera(vtkFieldData* fd, rg::Camera& c);

/// Patches -> polydata (one cell per patch, unshared double points), cell arrays
/// Reflectance, Emission, Normals, Area, SourceFace (= input cell id), PatchId.
void patchesToPolyData(const rg::PatchMesh& m, const std::vector<long long>& cellIds, vtkPolyData* out);

/// Triangles / convex quads with Reflectance and Emission cell arrays -> a patch mesh
/// (Normals used when present, else Newell's normal). Materials are deduplicated by value.
rg::PatchMesh polyDataToPatches(vtkPolyData* in);

// ---- radiosity solution -------------------------------------------------------------------
/// Leaf elements with Radiosity (= pi * Radiance), Radiance, Reflectance, Emission, PatchId,
/// Level, ElementId cell arrays.
void leavesToPolyData(const rg::RadiositySolver& s, vtkPolyData* out);
/// One line per link, receiver centroid -> source centroid, in the solver's order, with
/// FormFactor, FormFactorSpread, Visibility, VisClass, Rays, Receiver, Source cell arrays.
void linksToPolyData(const rg::RadiositySolver& s, vtkPolyData* out);
/// Every element (inner ones too) in solver order: cell i = element i, with ElementId, Parent,
/// FirstChild, Level, PatchId, Normals, Area, Reflectance, Emission, Radiance, Irradiance,
/// Radiosity cell arrays, and Exposure (its patch's) when the solution is clustered. Together
/// with the links this is the whole solution.
void hierarchyToPolyData(const rg::RadiositySolver& s, vtkPolyData* out);

/// Rebuild the patch mesh (the level-0 elements, in order) and the element / link vectors
/// that rg::RadiositySolution::restore() takes from the two polydata above.
void polyDataToSolution(vtkPolyData* hierarchy, vtkPolyData* links, rg::PatchMesh& mesh,
                        std::vector<rg::Element>& elements, std::vector<rg::Link>& links_out,
                        std::vector<double>& exposure);

// ---- images --------------------------------------------------------------------------------
/// rg::Image (row 0 = top) -> vtkImageData (row 0 = bottom): point arrays Radiance (3),
/// StdError (3), Samples (1), all float; Radiance is the active scalars.
void imageToVtk(const rg::Image& img, vtkImageData* out);
/// vtkImageData (2-D, z extent of 1) -> rg::Image. Radiance (or the active 3-component
/// scalars) is required; StdError and Samples are optional.
rg::Image vtkToImage(vtkImageData* in);
/// RequestInformation of an image source: whole extent width x height, unit spacing, origin 0,
/// 3-component float active scalars (the Radiance array imageToVtk makes).
void setImageInformation(vtkInformation* info, int width, int height);

// ---- progress --------------------------------------------------------------------------------
/// Reports the failure of an algorithm's RequestData: an abort (rg::ErrorKind::Aborted, after
/// AbortExecute) as a warning, anything else as an error. The caller empties its outputs.
void reportFailure(vtkAlgorithm* alg, const std::exception& e);

/// Progress adapter for the Core's callbacks: maps a phase's fraction into [lo, hi] of the
/// algorithm's progress, calls UpdateProgress only from the thread that created it (the one
/// running RequestData) and returns false once AbortExecute is set.
class Progress {
public:
  Progress(vtkAlgorithm* alg, double lo = 0, double hi = 1);
  bool operator()(double f);
  void setRange(double lo, double hi) { lo_ = lo; hi_ = hi; }

private:
  vtkAlgorithm* alg_;
  double lo_, hi_, last_ = -1;
  std::thread::id thread_;
};

} // namespace rgvtk
