// Renders the radiosity-coloured Cornell box mesh (leaf elements of vtkRGRadiosity, each cell
// coloured by its Radiosity, tone-mapped, no lighting) from the scene camera and compares it
// with ../Data/Baseline/TestRGRendering.png through vtkRegressionTestImage.
//   TestRGRendering SCENE.obj -V baseline.png -T tmpdir [--drop-blue]
// --drop-blue zeroes the blue channel of the colours: that run must FAIL the comparison
// (ctest runs it with WILL_FAIL), so the image test is shown to catch a lost channel.
#include "vtkRGMesher.h"
#include "vtkRGRadiosity.h"
#include "vtkRGSceneReader.h"

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRegressionTestImage.h>
#include <vtkRenderWindow.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: TestRGRendering SCENE.obj -V baseline.png -T tmpdir [--drop-blue]\n";
    return 2;
  }
  bool dropBlue = false;
  for (int i = 1; i < argc; ++i)
  {
    dropBlue = dropBlue || std::strcmp(argv[i], "--drop-blue") == 0;
  }

  vtkNew<vtkRGSceneReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<vtkRGMesher> mesher;
  mesher->SetInputConnection(reader->GetOutputPort());
  mesher->SetPatchSize(95); // finer patches, so the picture shows the solution's gradients
  vtkNew<vtkRGRadiosity> radiosity;
  radiosity->SetInputConnection(mesher->GetOutputPort());
  radiosity->SetEps(1e-3);
  radiosity->Update();
  vtkPolyData* leaves = radiosity->GetOutput(0);
  vtkDataArray* B = leaves->GetCellData()->GetArray("Radiosity");
  if (!B || leaves->GetNumberOfCells() == 0)
  {
    std::cerr << "no radiosity solution\n";
    return 1;
  }

  // Tone map: scale so that the brightest non-emitting element is 1, clamp, sRGB-like gamma.
  vtkDataArray* Le = leaves->GetCellData()->GetArray("Emission");
  double maxB = 0;
  for (vtkIdType i = 0; i < B->GetNumberOfTuples(); ++i)
  {
    double e[3];
    Le->GetTuple(i, e);
    if (e[0] + e[1] + e[2] == 0)
    {
      for (int c = 0; c < 3; ++c)
        maxB = std::max(maxB, B->GetComponent(i, c));
    }
  }
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetName("Colours");
  colours->SetNumberOfComponents(3);
  colours->SetNumberOfTuples(B->GetNumberOfTuples());
  for (vtkIdType i = 0; i < B->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      const double v = std::min(1.0, B->GetComponent(i, c) / maxB);
      double u = 255.0 * std::pow(v, 1.0 / 2.2) + 0.5;
      if (dropBlue && c == 2)
        u = 0;
      colours->SetComponent(i, c, u);
    }
  }
  leaves->GetCellData()->AddArray(colours);

  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(leaves);
  mapper->SetScalarModeToUseCellFieldData();
  mapper->SelectColorArray("Colours");
  mapper->SetColorModeToDirectScalars();
  mapper->ScalarVisibilityOn();
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->LightingOff();

  vtkNew<vtkRenderer> ren;
  ren->AddActor(actor);
  ren->SetBackground(0, 0, 0);
  vtkCamera* cam = ren->GetActiveCamera();
  vtkFieldData* fd = leaves->GetFieldData();
  cam->SetPosition(fd->GetArray("CameraEye")->GetTuple3(0));
  cam->SetFocalPoint(fd->GetArray("CameraTarget")->GetTuple3(0));
  cam->SetViewUp(fd->GetArray("CameraUp")->GetTuple3(0));
  cam->SetViewAngle(fd->GetArray("CameraFovY")->GetComponent(0, 0));
  ren->ResetCameraClippingRange();

  vtkNew<vtkRenderWindow> win;
  win->SetMultiSamples(0);
  win->SetSize(200, 200);
  win->AddRenderer(ren);
  vtkNew<vtkRenderWindowInteractor> iren;
  iren->SetRenderWindow(win);
  win->Render();

  const int result = vtkRegressionTestImage(win);
  // Flushed now: ctest looks for this line, and a crash after it (LeakSanitizer's tracer died
  // with signal 11 at exit once, under load, in the ASan build) would lose a buffered stdout.
  std::cout << "vtkRegressionTestImage: " << (result == vtkTesting::PASSED ? "passed" : "failed")
            << (dropBlue ? " (blue dropped)" : "") << std::endl;
  return result == vtkTesting::PASSED ? 0 : 1;
}
