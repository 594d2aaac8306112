/**
 * @class vtkRGSceneReader
 * @brief Reads a RadGather scene (OBJ + MTL) into vtkPolyData.
 *
 * Points are double precision; one polygon per OBJ face. Cell arrays: Reflectance (MTL Kd,
 * 3 components in [0,1)), Emission (MTL Ke, emitted radiance in W m^-2 sr^-1) and MaterialId.
 * Field data: MaterialNames and, when the OBJ has a `# radgather-camera` line, CameraEye,
 * CameraTarget, CameraUp (3 components) and CameraFovY (degrees), which vtkRGGather uses.
 * Read errors (missing file, syntax, bad material values, empty scene) are reported with
 * vtkErrorMacro, naming file and line, and leave the output empty.
 */
#ifndef vtkRGSceneReader_h
#define vtkRGSceneReader_h

#include "RadGatherFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class RADGATHERFILTERS_EXPORT vtkRGSceneReader : public vtkPolyDataAlgorithm
{
public:
  static vtkRGSceneReader* New();
  vtkTypeMacro(vtkRGSceneReader, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// OBJ file to read (its MTL files are found through mtllib, relative to it).
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

protected:
  vtkRGSceneReader();
  ~vtkRGSceneReader() override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;

private:
  vtkRGSceneReader(const vtkRGSceneReader&) = delete;
  void operator=(const vtkRGSceneReader&) = delete;
};

#endif
