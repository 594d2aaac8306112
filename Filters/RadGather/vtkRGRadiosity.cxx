#include "vtkRGRadiosity.h"
#include "vtkRGConvert.h"

#include "Error.h"

#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPolyData.h>

vtkStandardNewMacro(vtkRGRadiosity);

vtkRGRadiosity::vtkRGRadiosity() { this->SetNumberOfOutputPorts(3); }

namespace
{
void addStat(vtkFieldData* fd, const char* name, double v)
{
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->InsertNextValue(v);
  fd->AddArray(a);
}
}

int vtkRGRadiosity::RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out)
{
  vtkPolyData* input = vtkPolyData::GetData(in[0], 0);
  vtkPolyData* leaves = vtkPolyData::GetData(out, 0);
  vtkPolyData* links = vtkPolyData::GetData(out, 1);
  vtkPolyData* hierarchy = vtkPolyData::GetData(out, 2);
  leaves->Initialize();
  links->Initialize();
  hierarchy->Initialize();
  try
  {
    const rg::PatchMesh mesh = rgvtk::polyDataToPatches(input);
    rg::RadiosityOptions opt;
    opt.eps = this->Eps;
    opt.oracle = this->Oracle == ORACLE_SPREAD  ? rg::RadiosityOptions::Oracle::Spread
                 : this->Oracle == ORACLE_ERROR ? rg::RadiosityOptions::Oracle::Error
                                                : rg::RadiosityOptions::Oracle::BFA;
    opt.clustering = this->Clustering == CLUSTERING_ON
                       ? rg::RadiosityOptions::Clustering::On
                       : (this->Clustering == CLUSTERING_OFF ? rg::RadiosityOptions::Clustering::Off
                                                             : rg::RadiosityOptions::Clustering::Auto);
    opt.closure = this->Closure == CLOSURE_OFF ? rg::RadiosityOptions::Closure::Off : rg::RadiosityOptions::Closure::On;
    opt.refineOccluded = this->RefineOccluded ? rg::RadiosityOptions::RefineOccluded::On
                                              : rg::RadiosityOptions::RefineOccluded::Off;
    opt.sourceDetail =
      this->SourceDetail ? rg::RadiosityOptions::SourceDetail::On : rg::RadiosityOptions::SourceDetail::Off;
    opt.minAreaRel = this->MinArea;
    opt.tolerance = this->Tolerance;
    opt.seed = static_cast<uint64_t>(this->Seed);
    opt.visRays = this->VisRays;
    opt.partialRefine = this->PartialRefine;
    opt.memoryLimitGiB = this->MemoryLimit;
    opt.clusterOracle = this->ClusterOracle == CLUSTER_ORACLE_MAX ? rg::RadiosityOptions::ClusterOracle::Max
                                                                  : rg::RadiosityOptions::ClusterOracle::Deviation;
    opt.quadOrder = this->QuadOrder;
    opt.threads = this->Threads;
    rgvtk::Progress progress(this, 0.0, 0.95);
    opt.progress = [&progress](double f, const char*) { return progress(f); };
    rg::RadiositySolver solver(mesh, opt);
    solver.solve();
    rgvtk::leavesToPolyData(solver, leaves);
    this->UpdateProgress(0.97);
    rgvtk::linksToPolyData(solver, links);
    rgvtk::hierarchyToPolyData(solver, hierarchy);

    if (vtkFieldData* ifd = input->GetFieldData())
    {
      for (vtkPolyData* o : { leaves, links, hierarchy })
      {
        o->GetFieldData()->PassData(ifd);
      }
    }
    const rg::RadiosityStats& s = solver.stats();
    vtkFieldData* fd = leaves->GetFieldData();
    addStat(fd, "Patches", s.patches);
    addStat(fd, "Elements", s.elements);
    addStat(fd, "Leaves", s.leaves);
    addStat(fd, "Links", s.links);
    addStat(fd, "LinksFull", s.linksFull);
    addStat(fd, "LinksPartial", s.linksPartial);
    addStat(fd, "LinksOccluded", s.linksOccluded);
    addStat(fd, "Iterations", s.iterations);
    addStat(fd, "RefinePasses", s.refinePasses);
    addStat(fd, "ShadowRays", static_cast<double>(s.shadowRays));
    addStat(fd, "EmittedPower", s.emittedPower);
    addStat(fd, "TotalPower", s.totalPower);
    addStat(fd, "Converged", s.converged ? 1 : 0);
    addStat(fd, "SolveTime", s.timeTotal);
  }
  catch (const std::exception& e)
  {
    leaves->Initialize();
    links->Initialize();
    hierarchy->Initialize();
    rgvtk::reportFailure(this, e);
    return 0;
  }
  return 1;
}

void vtkRGRadiosity::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Eps: " << this->Eps << "\n"
     << indent << "Oracle: " << (this->Oracle == ORACLE_SPREAD ? "spread" : this->Oracle == ORACLE_ERROR ? "error" : "bfa") << "\n"
     << indent << "Clustering: " << this->Clustering << "\n"
     << indent << "Closure: " << (this->Closure == CLOSURE_OFF ? "off" : "on") << "\n"
     << indent << "RefineOccluded: " << (this->RefineOccluded ? "on" : "off") << "\n"
     << indent << "SourceDetail: " << (this->SourceDetail ? "on" : "off") << "\n"
     << indent << "MinArea: " << this->MinArea << "\n"
     << indent << "Tolerance: " << this->Tolerance << "\n"
     << indent << "Seed: " << this->Seed << "\n"
     << indent << "VisRays: " << this->VisRays << "\n"
     << indent << "PartialRefine: " << this->PartialRefine << "\n"
     << indent << "MemoryLimit: " << this->MemoryLimit << "\n"
     << indent << "ClusterOracle: " << (this->ClusterOracle == CLUSTER_ORACLE_MAX ? "max" : "deviation") << "\n"
     << indent << "QuadOrder: " << this->QuadOrder << "\n"
     << indent << "Threads: " << this->Threads << "\n";
}
