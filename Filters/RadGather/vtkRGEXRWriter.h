/**
 * @class vtkRGEXRWriter
 * @brief Writes vtkImageData to OpenEXR (rg::writeExr): channels R, G, B, StdError.R/G/B
 * and Samples, 32-bit float, ZIP compressed.
 *
 * Input: a 2-D image with a 3-component point array Radiance (or 3-component active
 * scalars); StdError (3) and Samples (1) are written when present, zeros otherwise. The
 * first row of the input (the bottom) becomes the EXR's last scanline.
 */
#ifndef vtkRGEXRWriter_h
#define vtkRGEXRWriter_h

#include "RadGatherFiltersModule.h"
#include "vtkWriter.h"

class vtkImageData;

class RADGATHERFILTERS_EXPORT vtkRGEXRWriter : public vtkWriter
{
public:
  static vtkRGEXRWriter* New();
  vtkTypeMacro(vtkRGEXRWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The .exr file to write.
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  vtkImageData* GetInput();

protected:
  vtkRGEXRWriter();
  ~vtkRGEXRWriter() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  void WriteData() override;

  char* FileName = nullptr;

private:
  vtkRGEXRWriter(const vtkRGEXRWriter&) = delete;
  void operator=(const vtkRGEXRWriter&) = delete;
};

#endif
