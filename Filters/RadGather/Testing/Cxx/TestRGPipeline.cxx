// The whole filter pipeline without rendering, and each filter's bad input, in one process:
// scene reader -> mesher -> radiosity -> gather -> EXR writer -> EXR reader on the Cornell box,
// then a missing scene, a scene with a bad face index, reflectance >= 1, a Reflectance array
// of the wrong size, a gather without the hierarchy's arrays and a truncated EXR.
//   TestRGPipeline SCENE.obj TMPDIR
// Checks: the gathered image is finite, positive where the box is, and reads back from EXR bit
// for bit; each bad input raises vtkErrorMacro (an ErrorEvent) naming the problem and leaves an
// empty output. Under scripts/sanitize.sh it runs instrumented with LeakSanitizer: it is the
// leak check of the filters (the Python tests run with the leak check off, see Python/).
#include "vtkRGEXRReader.h"
#include "vtkRGEXRWriter.h"
#include "vtkRGGather.h"
#include "vtkRGMesher.h"
#include "vtkRGRadiosity.h"
#include "vtkRGSceneReader.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace
{
int failures = 0;

void check(bool ok, const std::string& what)
{
  if (!ok)
  {
    std::cerr << "FAILED: " << what << "\n";
    ++failures;
  }
}

/// Collects the error messages of the algorithms it observes.
class ErrorLog : public vtkCommand
{
public:
  static ErrorLog* New() { return new ErrorLog; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    this->Messages += (data ? static_cast<const char*>(data) : "") + std::string("\n");
  }
  std::string Messages;
};

/// Updates alg, observing its errors and those of `upstream`; the messages raised.
std::string runWithErrors(vtkAlgorithm* alg, std::initializer_list<vtkAlgorithm*> upstream = {})
{
  vtkNew<ErrorLog> log;
  alg->AddObserver(vtkCommand::ErrorEvent, log);
  for (vtkAlgorithm* a : upstream)
  {
    a->AddObserver(vtkCommand::ErrorEvent, log);
  }
  alg->Update();
  alg->RemoveAllObservers();
  for (vtkAlgorithm* a : upstream)
  {
    a->RemoveAllObservers();
  }
  return log->Messages;
}

bool contains(const std::string& s, const std::string& part)
{
  return s.find(part) != std::string::npos;
}

/// A unit square in z = 0 as one quad.
vtkSmartPointer<vtkPolyData> square()
{
  auto pd = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> pts;
  pts->InsertNextPoint(0, 0, 0);
  pts->InsertNextPoint(1, 0, 0);
  pts->InsertNextPoint(1, 1, 0);
  pts->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> cells;
  const vtkIdType q[4] = { 0, 1, 2, 3 };
  cells->InsertNextCell(4, q);
  pd->SetPoints(pts);
  pd->SetPolys(cells);
  return pd;
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc < 3)
  {
    std::cerr << "usage: TestRGPipeline SCENE.obj TMPDIR\n";
    return 2;
  }
  const std::string tmp = argv[2];

  // ---- The pipeline on the Cornell box.
  vtkNew<vtkRGSceneReader> reader;
  reader->SetFileName(argv[1]);
  vtkNew<vtkRGMesher> mesher;
  mesher->SetInputConnection(reader->GetOutputPort());
  vtkNew<vtkRGRadiosity> radiosity;
  radiosity->SetInputConnection(mesher->GetOutputPort());
  radiosity->SetEps(1e-3);
  radiosity->SetThreads(2);
  vtkNew<vtkRGGather> gather;
  gather->SetHierarchyConnection(radiosity->GetOutputPort(2));
  gather->SetLinksConnection(radiosity->GetOutputPort(1));
  gather->SetWidth(32);
  gather->SetHeight(32);
  gather->SetSpp(8);
  gather->SetThreads(2);
  check(runWithErrors(gather, { reader, mesher, radiosity }).empty(), "the Cornell box pipeline raises no error");
  vtkImageData* img = gather->GetOutput();
  vtkDataArray* L = img->GetPointData()->GetArray("Radiance");
  check(L && L->GetNumberOfTuples() == 32 * 32 && L->GetNumberOfComponents() == 3, "a 32 x 32 RGB image");
  if (L)
  {
    double sum = 0;
    bool finite = true;
    for (vtkIdType i = 0; i < L->GetNumberOfTuples(); ++i)
    {
      for (int c = 0; c < 3; ++c)
      {
        const double v = L->GetComponent(i, c);
        finite = finite && std::isfinite(v) && v >= 0;
        sum += v;
      }
    }
    check(finite, "every pixel finite and non-negative");
    check(sum > 0, "the image is lit");
  }

  const std::string exr = tmp + "/pipeline.exr";
  vtkNew<vtkRGEXRWriter> writer;
  writer->SetInputConnection(gather->GetOutputPort());
  writer->SetFileName(exr.c_str());
  check(writer->Write() == 1, "EXR written");
  vtkNew<vtkRGEXRReader> exrReader;
  exrReader->SetFileName(exr.c_str());
  check(runWithErrors(exrReader).empty(), "EXR read back without error");
  vtkDataArray* back = exrReader->GetOutput()->GetPointData()->GetArray("Radiance");
  bool same = back && L && back->GetNumberOfTuples() == L->GetNumberOfTuples();
  for (vtkIdType i = 0; same && i < L->GetNumberOfTuples(); ++i)
  {
    for (int c = 0; c < 3; ++c)
    {
      same = same && float(back->GetComponent(i, c)) == float(L->GetComponent(i, c));
    }
  }
  check(same, "the EXR reads back bit for bit");

  // ---- Bad input: an error naming it, and an empty output.
  {
    vtkNew<vtkRGSceneReader> r;
    const std::string missing = tmp + "/no_such_scene.obj";
    r->SetFileName(missing.c_str());
    const std::string e = runWithErrors(r);
    check(contains(e, "no_such_scene.obj") && r->GetOutput()->GetNumberOfCells() == 0, "missing scene: " + e);

    const std::string bad = tmp + "/pipeline_bad.obj";
    std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 7\n";
    r->SetFileName(bad.c_str());
    const std::string e2 = runWithErrors(r);
    check(contains(e2, "pipeline_bad.obj") && r->GetOutput()->GetNumberOfCells() == 0, "bad face index: " + e2);
  }
  {
    vtkNew<vtkRGMesher> m;
    m->SetInputData(square());
    m->SetDefaultReflectance(1.5, 0.5, 0.5);
    const std::string e = runWithErrors(m);
    check(!e.empty() && m->GetOutput()->GetNumberOfCells() == 0, "reflectance 1.5: " + e);

    auto pd = square();
    vtkNew<vtkDoubleArray> refl;
    refl->SetName("Reflectance");
    refl->SetNumberOfComponents(3);
    refl->SetNumberOfTuples(3); // one cell
    refl->Fill(0.5);
    pd->GetCellData()->AddArray(refl);
    vtkNew<vtkRGMesher> m2;
    m2->SetInputData(pd);
    const std::string e2 = runWithErrors(m2);
    check(contains(e2, "Reflectance") && contains(e2, "tuples") && m2->GetOutput()->GetNumberOfCells() == 0,
      "Reflectance with 3 tuples for 1 cell: " + e2);
  }
  {
    vtkNew<vtkRGGather> g;
    g->SetInputData(0, square());
    vtkNew<vtkPolyData> noLinks;
    g->SetInputData(1, noLinks);
    g->SetWidth(8);
    g->SetHeight(8);
    const std::string e = runWithErrors(g);
    check(contains(e, "Parent") && g->GetOutput()->GetNumberOfPoints() == 0, "gather without hierarchy: " + e);
  }
  {
    std::ifstream in(exr, std::ios::binary);
    std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string cut = tmp + "/pipeline_truncated.exr";
    std::ofstream(cut, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size() / 2));
    vtkNew<vtkRGEXRReader> er;
    er->SetFileName(cut.c_str());
    const std::string e = runWithErrors(er);
    check(!e.empty() && er->GetOutput()->GetNumberOfPoints() == 0, "truncated EXR: " + e);
  }

  if (failures == 0)
  {
    std::cout << "pipeline ok\n";
  }
  return failures == 0 ? 0 : 1;
}
