#include "vtkRGEXRReader.h"
#include "vtkRGConvert.h"

#include "Error.h"

#include <vtkDataObject.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkStreamingDemandDrivenPipeline.h>

/// The image read in RequestInformation (the EXR header and pixels come in one read).
struct vtkRGEXRReaderCache
{
  bool valid = false;
  rg::Image image;
};

vtkStandardNewMacro(vtkRGEXRReader);

vtkRGEXRReader::vtkRGEXRReader()
  : Cache(new vtkRGEXRReaderCache)
{
  this->SetNumberOfInputPorts(0);
}

vtkRGEXRReader::~vtkRGEXRReader() { this->SetFileName(nullptr); }

int vtkRGEXRReader::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out)
{
  this->Cache->valid = false;
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro(<< "no FileName given");
    return 0;
  }
  try
  {
    this->Cache->image = rg::readExr(this->FileName);
    this->Cache->valid = true;
  }
  catch (const std::exception& e)
  {
    vtkErrorMacro(<< e.what());
    return 0;
  }
  rgvtk::setImageInformation(out->GetInformationObject(0), this->Cache->image.width,
                               this->Cache->image.height);
  return 1;
}

int vtkRGEXRReader::RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out)
{
  vtkImageData* output = vtkImageData::GetData(out, 0);
  output->Initialize();
  if (!this->Cache->valid)
  {
    vtkErrorMacro(<< "no image was read");
    return 0;
  }
  rgvtk::imageToVtk(this->Cache->image, output);
  return 1;
}

void vtkRGEXRReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
}
