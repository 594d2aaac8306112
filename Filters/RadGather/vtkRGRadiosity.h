/**
 * @class vtkRGRadiosity
 * @brief Hierarchical radiosity (rg::RadiositySolver) over the patches of vtkRGMesher.
 *
 * Input: triangles / convex quads with cell arrays Reflectance and Emission (Normals and
 * SourceFace are used when present), e.g. the output of vtkRGMesher.
 *
 * Outputs (all vtkPolyData, so each can be written to .vtp, or together to .vtm):
 *  - port 0, "Elements": the leaf elements, cell data Radiosity (RGB, = pi * Radiance,
 *    W m^-2 per channel), Radiance, Reflectance, Emission, PatchId, Level, ElementId; field
 *    data with the solver statistics (Elements, Leaves, Links, Iterations, EmittedPower,
 *    TotalPower, Converged, ...).
 *  - port 1, "Links": one line per link from the receiver's centroid to the source's, in the
 *    solver's order, with cell data FormFactor, FormFactorSpread, Visibility, VisClass
 *    (0 full, 1 partial, 2 occluded), Rays, Receiver and Source (element ids).
 *  - port 2, "Hierarchy": every element, inner ones too, cell i = element i, with cell data
 *    ElementId, Parent, FirstChild, Level, PatchId, Normals, Area, Reflectance, Emission,
 *    Radiance, Irradiance and Radiosity.
 * Ports 1 and 2 together are the whole solution: vtkRGGather rebuilds the solver from them
 * (rg::RadiositySolution::restore), also after a round trip through files.
 * The input's field data (e.g. the camera) is passed to all outputs.
 */
#ifndef vtkRGRadiosity_h
#define vtkRGRadiosity_h

#include "RadGatherFiltersModule.h"
#include "vtkPolyDataAlgorithm.h"

class RADGATHERFILTERS_EXPORT vtkRGRadiosity : public vtkPolyDataAlgorithm
{
public:
  static vtkRGRadiosity* New();
  vtkTypeMacro(vtkRGRadiosity, vtkPolyDataAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum OracleType
  {
    ORACLE_BFA = 0,   ///< estimate pi * L_source * F * A_receiver (Hanrahan et al.)
    ORACLE_SPREAD = 1, ///< spread of the point form factor over the receiver
    ORACLE_ERROR = 2   ///< receiver reflectance x the kernel's variation (RenderPark's)
  };

  ///@{
  /// Refine a link when its error estimate exceeds Eps times the total emitted power.
  /// Default 5e-5.
  vtkSetClampMacro(Eps, double, 1e-12, VTK_DOUBLE_MAX);
  vtkGetMacro(Eps, double);
  ///@}

  ///@{
  /// Refinement oracle, ORACLE_BFA (default), ORACLE_SPREAD or ORACLE_ERROR.
  vtkSetClampMacro(Oracle, int, ORACLE_BFA, ORACLE_ERROR);
  vtkGetMacro(Oracle, int);
  ///@}

  enum ClusteringMode
  {
    CLUSTERING_OFF = 0, ///< every pair of facing patches is linked
    CLUSTERING_ON = 1,  ///< links may start from clusters of patches (O(n log n) linking)
    CLUSTERING_AUTO = 2 ///< on from 1000 patches (default)
  };

  ///@{
  /// Clustering of the patches, CLUSTERING_OFF, CLUSTERING_ON or CLUSTERING_AUTO (default).
  vtkSetClampMacro(Clustering, int, CLUSTERING_OFF, CLUSTERING_AUTO);
  vtkGetMacro(Clustering, int);
  ///@}

  enum ClosureMode
  {
    CLOSURE_OFF = 0,
    CLOSURE_ON = 1
  };
  /// Closure correction (rg::RadiosityOptions::closure): each leaf's gather over element sources
  /// is scaled by its own closure over the hierarchy's, so that a closed furnace is exact at
  /// every leaf. CLOSURE_ON (default) or CLOSURE_OFF (classical hierarchical radiosity).
  ///@{
  vtkSetClampMacro(Closure, int, CLOSURE_OFF, CLOSURE_ON);
  vtkGetMacro(Closure, int);
  /// Links whose shadow rays were all blocked (rg::RadiosityOptions::refineOccluded): 1
  /// (default) refines them by the oracle at visibility 1/(rays + 2), so a gap the rays missed
  /// is found on their sub-pairs; 0 never refines them.
  vtkSetClampMacro(RefineOccluded, int, 0, 1);
  vtkGetMacro(RefineOccluded, int);
  /// Source detail (rg::RadiosityOptions::sourceDetail): 1 (default) re-solves with each link
  /// reading a subdivided source's radiance as its parts' average weighted by their point form
  /// factors from the receiver; 0 keeps the source's area average.
  vtkSetClampMacro(SourceDetail, int, 0, 1);
  vtkGetMacro(SourceDetail, int);
  ///@}

  ///@{
  /// Smallest element area relative to the total scene area. Default 1e-5.
  vtkSetClampMacro(MinArea, double, 0.0, 1.0);
  vtkGetMacro(MinArea, double);
  ///@}

  ///@{
  /// Stop the iteration when the relative change of total power is below this. Default 1e-5.
  vtkSetClampMacro(Tolerance, double, 1e-15, 1.0);
  vtkGetMacro(Tolerance, double);
  ///@}

  ///@{
  /// Seed of the shadow-ray streams (results do not depend on the thread count). Default 1.
  vtkSetClampMacro(Seed, int, 0, VTK_INT_MAX);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Shadow rays per link (a k x k stratified pattern), 1..255. Default 16.
  /// Clustered solves: a partly visible cluster link refines at this times its bound (1 to 1e6;
  /// default 16; see rg::RadiosityOptions::partialRefine).
  vtkSetClampMacro(PartialRefine, double, 1.0, 1e6);
  vtkGetMacro(PartialRefine, double);
  /// Clustered solves: what raises a partly visible cluster link's bound (see
  /// rg::RadiosityOptions::clusterOracle): CLUSTER_ORACLE_DEVIATION (default), the source
  /// cluster's radiance deviation, or CLUSTER_ORACLE_MAX, its brightest patch.
  enum ClusterOracleType
  {
    CLUSTER_ORACLE_DEVIATION = 0,
    CLUSTER_ORACLE_MAX = 1
  };
  vtkSetClampMacro(ClusterOracle, int, CLUSTER_ORACLE_DEVIATION, CLUSTER_ORACLE_MAX);
  vtkGetMacro(ClusterOracle, int);
  /// GiB the solver's links and elements may take (0, the default: three quarters of the
  /// machine's memory); past it the filter reports an error and outputs nothing.
  vtkSetClampMacro(MemoryLimit, double, 0.0, 1e6);
  vtkGetMacro(MemoryLimit, double);
  vtkSetClampMacro(VisRays, int, 1, 255);
  vtkGetMacro(VisRays, int);
  ///@}

  ///@{
  /// Gauss points per dimension on the receiver for form factors, 1..8. Default 3.
  vtkSetClampMacro(QuadOrder, int, 1, 8);
  vtkGetMacro(QuadOrder, int);
  ///@}

  ///@{
  /// Worker threads; 0 (default) uses all cores. The result is identical for any value.
  vtkSetClampMacro(Threads, int, 0, 1024);
  vtkGetMacro(Threads, int);
  ///@}

protected:
  vtkRGRadiosity();
  ~vtkRGRadiosity() override = default;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Eps = 5e-5;
  int Oracle = ORACLE_BFA;
  int Clustering = CLUSTERING_AUTO;
  int Closure = CLOSURE_ON;
  int RefineOccluded = 1;
  int SourceDetail = 1;
  double MinArea = 1e-5;
  double Tolerance = 1e-5;
  int Seed = 1;
  int VisRays = 16;
  double PartialRefine = 16;
  int ClusterOracle = CLUSTER_ORACLE_DEVIATION;
  double MemoryLimit = 0;
  int QuadOrder = 3;
  int Threads = 0;

private:
  vtkRGRadiosity(const vtkRGRadiosity&) = delete;
  void operator=(const vtkRGRadiosity&) = delete;
};

#endif
