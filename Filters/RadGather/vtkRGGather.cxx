#include "vtkRGGather.h"
#include "vtkRGConvert.h"

#include "Error.h"
#include "gather/Estimator.h"

#include <vtkCamera.h>
#include <vtkDataObject.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <memory>

/// The radiosity solution restored from the two inputs (no solver is built), kept while they
/// are unchanged. The mesh must outlive the solution (it keeps a reference to it).
struct vtkRGGatherCache
{
  vtkMTimeType hierarchyTime = 0, linksTime = 0;
  vtkPolyData* hierarchy = nullptr;
  vtkPolyData* links = nullptr;
  rg::PatchMesh mesh;
  std::unique_ptr<rg::RadiositySolution> solution;
};

vtkStandardNewMacro(vtkRGGather);
vtkCxxSetObjectMacro(vtkRGGather, Camera, vtkCamera);

vtkRGGather::vtkRGGather()
  : Cache(new vtkRGGatherCache)
{
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(1);
}

vtkRGGather::~vtkRGGather() { this->SetCamera(nullptr); }

vtkMTimeType vtkRGGather::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->Camera)
  {
    t = std::max(t, this->Camera->GetMTime());
  }
  return t;
}

void vtkRGGather::SetEstimatorName(const char* name)
{
  const int i = rg::estimatorIndex(name ? name : "");
  if (i < 0)
  {
    vtkErrorMacro(<< "unknown estimator '" << (name ? name : "") << "' (" << rg::estimatorNames() << ")");
    return;
  }
  this->SetEstimator(i);
}

const char* vtkRGGather::GetEstimatorName()
{
  return rg::estimatorRegistry()[static_cast<size_t>(this->Estimator)]->name;
}

void vtkRGGather::SetMethodName(const char* name)
{
  try
  {
    this->SetMethod(static_cast<int>(rg::parseMethod(name ? name : "")));
  }
  catch (const rg::Error& e)
  {
    vtkErrorMacro(<< e.what());
  }
}

void vtkRGGather::SetColourName(const char* name)
{
  try
  {
    this->SetColour(static_cast<int>(rg::parseColour(name ? name : "")));
  }
  catch (const rg::Error& e)
  {
    vtkErrorMacro(<< e.what());
  }
}

int vtkRGGather::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkRGGather::RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out)
{
  rgvtk::setImageInformation(out->GetInformationObject(0), this->Width, this->Height);
  return 1;
}

int vtkRGGather::RequestUpdateExtent(vtkInformation*, vtkInformationVector** in, vtkInformationVector*)
{
  // The whole solution is needed for any part of the image.
  for (int port = 0; port < 2; ++port)
  {
    if (vtkInformation* info = in[port]->GetInformationObject(0))
    {
      info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(), 0);
      info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(), 1);
      info->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
    }
  }
  return 1;
}

int vtkRGGather::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out)
{
  vtkPolyData* hierarchy = vtkPolyData::GetData(in[0], 0);
  vtkPolyData* links = vtkPolyData::GetData(in[1], 0);
  vtkImageData* output = vtkImageData::GetData(out, 0);
  output->Initialize();
  vtkRGGatherCache& c = *this->Cache;
  try
  {
    if (!hierarchy || !links)
    {
      throw rg::Error("gather: needs the element hierarchy (port 0) and the links (port 1)");
    }
    if (!c.solution || c.hierarchy != hierarchy || c.links != links ||
      c.hierarchyTime != hierarchy->GetMTime() || c.linksTime != links->GetMTime())
    {
      c.solution.reset();
      std::vector<rg::Element> elements;
      std::vector<rg::Link> ls;
      std::vector<double> exposure;
      rgvtk::polyDataToSolution(hierarchy, links, c.mesh, elements, ls, exposure);
      c.solution = std::make_unique<rg::RadiositySolution>(
        rg::RadiositySolution::restore(c.mesh, std::move(elements), std::move(ls), std::move(exposure)));
      c.hierarchy = hierarchy;
      c.links = links;
      c.hierarchyTime = hierarchy->GetMTime();
      c.linksTime = links->GetMTime();
      ++this->RestoreCount;
    }
    this->UpdateProgress(0.02);

    rg::GatherOptions go;
    go.estimator = rg::estimatorRegistry()[static_cast<size_t>(this->Estimator)]->name;
    go.method = static_cast<rg::Method>(this->Method);
    go.colour = static_cast<rg::ColourMode>(this->Colour);
    go.width = this->Width;
    go.height = this->Height;
    go.spp = this->Spp;
    go.hitSamples = this->HitSamples;
    go.seed = static_cast<uint64_t>(this->Seed);
    go.threads = this->Threads;
    go.occludedWeight = this->OccludedWeight;
    go.linkCandidates = this->LinkCandidates;
    go.maxRejection = this->MaxRejection;
    go.neeSumLimit = this->NeeSumLimit;
    go.misHemisphere = this->MisHemisphere;
    go.bounces = this->Bounces;
    go.nearFactor = this->NearFactor;
    go.read = this->Read == 0 ? rg::GatherOptions::Read::Flat
              : this->Read == 1 ? rg::GatherOptions::Read::Linear : rg::GatherOptions::Read::Gathered;
    go.unbiased = this->UnbiasedProbability;
    go.controlTerms = this->ControlTerms;
    go.indirectSamples = this->IndirectSamples;
    go.guide = this->Guide;
    go.guideCells = this->GuideCells;
    go.guideFloor = this->GuideFloor;
    go.lightAreaBeyond = this->LightAreaBeyond;
    if (this->Camera)
    {
      double v[3];
      this->Camera->GetPosition(v);
      go.camera.eye = rg::Vec3(v[0], v[1], v[2]);
      this->Camera->GetFocalPoint(v);
      go.camera.target = rg::Vec3(v[0], v[1], v[2]);
      this->Camera->GetViewUp(v);
      go.camera.up = rg::Vec3(v[0], v[1], v[2]);
      go.camera.fovyDeg = this->Camera->GetViewAngle();
    }
    else if (!(this->UseSceneCamera && rgvtk::readCamera(hierarchy->GetFieldData(), go.camera)))
    {
      go.camera.eye = rg::Vec3(this->Eye[0], this->Eye[1], this->Eye[2]);
      go.camera.target = rg::Vec3(this->Target[0], this->Target[1], this->Target[2]);
      go.camera.up = rg::Vec3(this->Up[0], this->Up[1], this->Up[2]);
      go.camera.fovyDeg = this->FovY;
    }
    rgvtk::Progress progress(this, 0.02, 0.98);
    go.progress = [&progress](double f) { return progress(f); };

    rg::Gatherer gatherer(*c.solution, go);
    const rg::Image img = gatherer.render();
    rgvtk::imageToVtk(img, output);
  }
  catch (const std::exception& e)
  {
    output->Initialize();
    rgvtk::reportFailure(this, e);
    return 0;
  }
  return 1;
}

void vtkRGGather::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Estimator: " << this->GetEstimatorName() << "\n"
     << indent << "Method: " << rg::methodName(static_cast<rg::Method>(this->Method)) << "\n"
     << indent << "Colour: " << rg::colourName(static_cast<rg::ColourMode>(this->Colour)) << "\n"
     << indent << "Spp: " << this->Spp << "\n"
     << indent << "HitSamples: " << this->HitSamples << "\n"
     << indent << "MaxRejection: " << this->MaxRejection << "\n"
     << indent << "NeeSumLimit: " << this->NeeSumLimit << "\n"
     << indent << "MisHemisphere: " << this->MisHemisphere << "\n"
     << indent << "Bounces: " << this->Bounces << "\n"
     << indent << "NearFactor: " << this->NearFactor << "\n"
     << indent << "Read: " << (this->Read == 0 ? "flat" : this->Read == 1 ? "linear" : "gathered") << "\n"
     << indent << "UnbiasedProbability: " << this->UnbiasedProbability << "\n"
     << indent << "ControlTerms: " << this->ControlTerms << "\n"
     << indent << "IndirectSamples: " << this->IndirectSamples << "\n"
     << indent << "Guide: " << this->Guide << "\n"
     << indent << "GuideCells: " << this->GuideCells << "\n"
     << indent << "GuideFloor: " << this->GuideFloor << "\n"
     << indent << "LightAreaBeyond: " << this->LightAreaBeyond << "\n"
     << indent << "OccludedWeight: " << this->OccludedWeight << "\n"
     << indent << "LinkCandidates: " << this->LinkCandidates << "\n"
     << indent << "Seed: " << this->Seed << "\n"
     << indent << "Size: " << this->Width << " x " << this->Height << "\n"
     << indent << "Threads: " << this->Threads << "\n"
     << indent << "UseSceneCamera: " << this->UseSceneCamera << "\n"
     << indent << "Camera: " << this->Camera << "\n";
}
