#include "vtkRGMesher.h"
#include "vtkRGConvert.h"

#include "Error.h"

#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkRGMesher);

vtkRGMesher::vtkRGMesher() = default;

namespace
{
void addCount(vtkFieldData* fd, const char* name, int v)
{
  vtkNew<vtkIntArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}
}

int vtkRGMesher::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out)
{
  vtkPolyData* input = vtkPolyData::GetData(in[0], 0);
  vtkPolyData* output = vtkPolyData::GetData(out, 0);
  output->Initialize();
  try
  {
    std::vector<long long> cellIds;
    int skipped = 0;
    const rg::Scene scene = rgvtk::polyDataToScene(input, this->UseCellMaterials != 0,
      this->DefaultReflectance, this->DefaultEmission, cellIds, skipped);
    this->UpdateProgress(0.1);
    rg::MeshOptions opt;
    opt.maxEdge = this->PatchSize;
    opt.contactGap = this->ContactGap;
    const rg::PatchMesh mesh = rg::meshScene(scene, opt);
    this->UpdateProgress(0.9);
    rgvtk::patchesToPolyData(mesh, cellIds, output);
    vtkFieldData* fd = output->GetFieldData();
    if (input->GetFieldData())
    {
      fd->PassData(input->GetFieldData());
    }
    addCount(fd, "InputFaces", mesh.report.inputFaces);
    addCount(fd, "DroppedDegenerate", mesh.report.droppedDegenerate);
    addCount(fd, "DroppedSelfIntersecting", mesh.report.droppedSelfIntersecting);
    addCount(fd, "DroppedDuplicate", mesh.report.droppedDuplicate);
    if (mesh.report.droppedDuplicate > 0)
    {
      const std::string w = rg::duplicateFacesWarning(mesh.report,
        "input cell " + std::to_string(cellIds[size_t(mesh.report.firstDuplicate)]),
        "cell " + std::to_string(cellIds[size_t(mesh.report.firstDuplicateOf)]));
      vtkWarningMacro(<< w);
    }
    addCount(fd, "Triangulated", mesh.report.triangulated);
    addCount(fd, "Imprinted", mesh.report.imprinted);
    addCount(fd, "SkippedCells", skipped);
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkRGMesher::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PatchSize: " << this->PatchSize << "\n";
  os << indent << "ContactGap: " << this->ContactGap << "\n";
  os << indent << "UseCellMaterials: " << this->UseCellMaterials << "\n";
  os << indent << "DefaultReflectance: " << this->DefaultReflectance[0] << " "
     << this->DefaultReflectance[1] << " " << this->DefaultReflectance[2] << "\n";
  os << indent << "DefaultEmission: " << this->DefaultEmission[0] << " " << this->DefaultEmission[1]
     << " " << this->DefaultEmission[2] << "\n";
}
