/**
 * @class vtkRGEXRReader
 * @brief Reads an OpenEXR image (rg::readExr) into vtkImageData.
 *
 * Point arrays Radiance (R, G, B; the active scalars), StdError (StdError.R/G/B, zero when
 * absent) and Samples (zero when absent), all float. The first row of the output is the
 * bottom of the picture (the EXR's last scanline), as everywhere in VTK.
 */
#ifndef vtkRGEXRReader_h
#define vtkRGEXRReader_h

#include "RadGatherFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

struct vtkRGEXRReaderCache;

class RADGATHERFILTERS_EXPORT vtkRGEXRReader : public vtkImageAlgorithm
{
public:
  static vtkRGEXRReader* New();
  vtkTypeMacro(vtkRGEXRReader, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .exr file.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

protected:
  vtkRGEXRReader();
  ~vtkRGEXRReader() override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;

private:
  vtkRGEXRReader(const vtkRGEXRReader&) = delete;
  void operator=(const vtkRGEXRReader&) = delete;
  std::unique_ptr<vtkRGEXRReaderCache> Cache;
};

#endif
