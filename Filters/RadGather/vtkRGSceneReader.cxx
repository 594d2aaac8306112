#include "vtkRGSceneReader.h"
#include "vtkRGConvert.h"

#include "Error.h"

#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkRGSceneReader);

vtkRGSceneReader::vtkRGSceneReader() { this->SetNumberOfInputPorts(0); }
vtkRGSceneReader::~vtkRGSceneReader() { this->SetFileName(nullptr); }

int vtkRGSceneReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out)
{
  vtkPolyData* output = vtkPolyData::GetData(out, 0);
  output->Initialize();
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "no FileName given");
    return 0;
  }
  try
  {
    rgvtk::sceneToPolyData(rg::loadScene(this->FileName), output);
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    vtkErrorMacro(<< e.what());
    return 0;
  }
  return 1;
}

void vtkRGSceneReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
