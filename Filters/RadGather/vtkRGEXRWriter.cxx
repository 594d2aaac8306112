#include "vtkRGEXRWriter.h"
#include "vtkRGConvert.h"

#include "Error.h"

#include <vtkErrorCode.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkObjectFactory.h>

vtkStandardNewMacro(vtkRGEXRWriter);

vtkRGEXRWriter::vtkRGEXRWriter() = default;
vtkRGEXRWriter::~vtkRGEXRWriter() { this->SetFileName(nullptr); }

vtkImageData* vtkRGEXRWriter::GetInput()
{
  return vtkImageData::SafeDownCast(this->Superclass::GetInput());
}

int vtkRGEXRWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

void vtkRGEXRWriter::WriteData()
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "no FileName given");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  vtkImageData* input = this->GetInput();
  if (!input)
  {
    vtkErrorMacro(<< "no input image");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return;
  }
  try
  {
    rg::writeExr(this->FileName, rgvtk::vtkToImage(input));
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
  }
}

void vtkRGEXRWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
