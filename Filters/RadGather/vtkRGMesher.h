/**
 * @class vtkRGMesher
 * @brief Turns polygons into radiosity patches (planar triangles and convex quads).
 *
 * Input: any vtkPolyData; its polygons are meshed by rg::meshScene (CGAL), vertex, line and
 * strip cells are ignored. Materials come from the cell arrays Reflectance and Emission
 * (3 components each) when UseCellMaterials is on and they are present, otherwise from
 * DefaultReflectance / DefaultEmission for the whole input.
 *
 * Output: one cell per patch (unshared double points) with cell arrays Reflectance,
 * Emission, Normals, Area, PatchId and SourceFace (the input cell id the patch came from).
 * The input's field data (e.g. the scene camera) is passed on; the field arrays
 * InputFaces, DroppedDegenerate, DroppedSelfIntersecting, DroppedDuplicate, Triangulated and SkippedCells
 * report what the mesher did.
 */
#ifndef vtkRGMesher_h
#define vtkRGMesher_h

#include "RadGatherFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class RADGATHERFILTERS_EXPORT vtkRGMesher : public vtkPolyDataAlgorithm
{
public:
  static vtkRGMesher* New();
  vtkTypeMacro(vtkRGMesher, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Longest patch edge in scene units; 0 keeps the input polygons (only splitting what is
  /// not a planar triangle or convex quad). Default 0.
  vtkSetClampMacro(PatchSize, double, 0.0, VTK_DOUBLE_MAX);
  vtkGetMacro(PatchSize, double);
  ///@}

  ///@{
  /// Contact imprinting: edges of other polygons within this distance of a polygon's plane
  /// (relative to the scene's diagonal) are cut into it, so that no patch straddles the line
  /// where an object rests on it. 0: off. Default 1e-3.
  vtkSetClampMacro(ContactGap, double, 0.0, 1.0);
  vtkGetMacro(ContactGap, double);
  ///@}

  ///@{
  /// Take materials from the Reflectance / Emission cell arrays when present. Default on.
  vtkSetMacro(UseCellMaterials, vtkTypeBool);
  vtkGetMacro(UseCellMaterials, vtkTypeBool);
  vtkBooleanMacro(UseCellMaterials, vtkTypeBool);
  ///@}

  ///@{
  /// Material of cells without material arrays: reflectance in [0,1) (default 0.5 grey) and
  /// emitted radiance >= 0 in W m^-2 sr^-1 (default 0).
  vtkSetVector3Macro(DefaultReflectance, double);
  vtkGetVector3Macro(DefaultReflectance, double);
  vtkSetVector3Macro(DefaultEmission, double);
  vtkGetVector3Macro(DefaultEmission, double);
  ///@}

protected:
  vtkRGMesher();
  ~vtkRGMesher() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double PatchSize = 0.0;
  double ContactGap = 1e-3;
  vtkTypeBool UseCellMaterials = 1;
  double DefaultReflectance[3] = { 0.5, 0.5, 0.5 };
  double DefaultEmission[3] = { 0.0, 0.0, 0.0 };

private:
  vtkRGMesher(const vtkRGMesher&) = delete;
  void operator=(const vtkRGMesher&) = delete;
};

#endif
