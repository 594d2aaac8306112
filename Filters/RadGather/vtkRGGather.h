/**
 * @class vtkRGGather
 * @brief Per-pixel Monte Carlo final gather (rg::Gatherer) of a radiosity solution.
 *
 * Inputs: port 0 the element hierarchy (vtkRGRadiosity output port 2), port 1 the links
 * (vtkRGRadiosity output port 1), either straight from the filter or read back from files.
 * The solution is rebuilt from them with rg::RadiositySolution::restore (no solver) and kept while the inputs
 * do not change, so a new camera or sample count re-runs the gather only.
 *
 * Output: a Width x Height vtkImageData (spacing 1, origin 0, first row = bottom of the
 * picture) with float point arrays Radiance (RGB, W m^-2 sr^-1; the active scalars),
 * StdError (RGB, standard error of each pixel's estimate) and Samples.
 *
 * Camera: a vtkCamera set with SetCamera() (Position, FocalPoint, ViewUp, ViewAngle) wins;
 * otherwise, with UseSceneCamera on (default), the CameraEye/Target/Up/FovY field arrays of
 * the hierarchy input (from the OBJ's radgather-camera line); otherwise Eye, Target, Up and
 * FovY.
 */
#ifndef vtkRGGather_h
#define vtkRGGather_h

#include "RadGatherFiltersModule.h"
#include "vtkImageAlgorithm.h"

#include <memory>

class vtkCamera;
struct vtkRGGatherCache;

class RADGATHERFILTERS_EXPORT vtkRGGather : public vtkImageAlgorithm
{
public:
  static vtkRGGather* New();
  vtkTypeMacro(vtkRGGather, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /// Estimators: the indices of rg::estimatorRegistry() (gather/Estimator.h), which also feeds
  /// the ParaView drop-down; a test checks that the three agree.
  enum EstimatorType
  {
    HEMISPHERE = 0,  ///< "hemisphere": cosine-weighted hemisphere sampling
    NEXT_EVENT,      ///< "nee": emitters sampled explicitly + hemisphere (default)
    FORM_FACTORS,    ///< "formfactors": sum over the links of L_j F(dA_x -> j)
    LINKS,           ///< "links": link importance sampling, then Method (the paper)
    FLAT,            ///< "flat": the radiosity solution, constant per element
    GOURAUD,         ///< "gouraud": the radiosity solution, interpolated
    MIS              ///< "mis": links (method B) + cosine hemisphere, one-sample MIS
  };
  enum MethodType
  {
    METHOD_A = 0, ///< area sampling
    METHOD_B,     ///< solid angle sampling (default)
    METHOD_C,     ///< cosine-box rejection
    METHOD_D      ///< analytic
  };
  enum ColourType
  {
    COLOUR_SUM = 0, ///< one link choice per channel sum
    COLOUR_BALANCE  ///< balance heuristic over the channels (default)
  };

  /// Element hierarchy (port 0) and links (port 1) from algorithm outputs.
  void SetHierarchyConnection(vtkAlgorithmOutput* a) { this->SetInputConnection(0, a); }
  void SetLinksConnection(vtkAlgorithmOutput* a) { this->SetInputConnection(1, a); }

  ///@{
  /// Estimator, one of EstimatorType; default NEXT_EVENT. SetEstimatorName takes the registry's
  /// names (hemisphere, nee, formfactors, links, flat, gouraud, mis).
  vtkSetClampMacro(Estimator, int, HEMISPHERE, MIS);
  vtkGetMacro(Estimator, int);
  void SetEstimatorName(const char* name);
  const char* GetEstimatorName();
  ///@}

  ///@{
  /// Method of the links estimator, METHOD_A..METHOD_D (names A, B, C, D); default B.
  vtkSetClampMacro(Method, int, METHOD_A, METHOD_D);
  vtkGetMacro(Method, int);
  void SetMethodName(const char* name);
  ///@}

  ///@{
  /// Colour handling of the links estimator (names sum, balance); default balance.
  vtkSetClampMacro(Colour, int, COLOUR_SUM, COLOUR_BALANCE);
  vtkGetMacro(Colour, int);
  void SetColourName(const char* name);
  ///@}

  ///@{
  /// Samples per pixel (stratified, jittered). Default 16.
  vtkSetClampMacro(Spp, int, 1, 1 << 20);
  vtkGetMacro(Spp, int);
  ///@}

  ///@{
  /// Gather samples per camera sample: they share its ray, point location and sampling table,
  /// and their shadow rays go to Embree as packets. Samples per pixel = Spp * HitSamples.
  /// Default 1.
  vtkSetClampMacro(HitSamples, int, 1, 1 << 16);
  vtkGetMacro(HitSamples, int);
  ///@}

  ///@{
  /// Seed of the pixel sample streams. Default 1.
  vtkSetClampMacro(Seed, int, 0, VTK_INT_MAX);
  vtkGetMacro(Seed, int);
  ///@}

  ///@{
  /// Image size in pixels. Default 256 x 256.
  vtkSetClampMacro(Width, int, 1, 16384);
  vtkGetMacro(Width, int);
  vtkSetClampMacro(Height, int, 1, 16384);
  vtkGetMacro(Height, int);
  ///@}

  ///@{
  /// Worker threads; 0 (default) uses all cores. The image is identical for any value.
  vtkSetClampMacro(Threads, int, 0, 1024);
  vtkGetMacro(Threads, int);
  ///@}

  ///@{
  /// Weight of links the solver found occluded, relative to F*L (keeps the links estimator
  /// unbiased if the solver's rays missed a gap). Default 0.1.
  vtkSetClampMacro(OccludedWeight, double, 0.0, 1.0);
  vtkGetMacro(OccludedWeight, double);
  ///@}

  ///@{
  /// Links estimator: resample the link choice from this many candidates by their point
  /// contribution (0, the default: the table's choice by F vis L, the paper's).
  vtkSetClampMacro(LinkCandidates, int, 0, 1024);
  vtkGetMacro(LinkCandidates, int);
  ///@}

  ///@{
  /// Method C: tries of the (theta,phi)-box sampler before falling back to B; default 16.
  vtkSetClampMacro(MaxRejection, int, 1, 1 << 20);
  vtkGetMacro(MaxRejection, int);
  ///@}

  ///@{
  /// nee: sum over all emitter patches up to this many, else pick one by power; default 8.
  vtkSetClampMacro(NeeSumLimit, int, 0, 1 << 30);
  vtkGetMacro(NeeSumLimit, int);
  ///@}

  ///@{
  /// mis: probability of the cosine-hemisphere strategy (else links, method B); default 0.5.
  vtkSetClampMacro(MisHemisphere, double, 1e-9, 1.0);
  vtkGetMacro(MisHemisphere, double);
  ///@}

  ///@{
  /// nee: bounces before the gather reads the radiosity solution (1: the final gather).
  vtkSetClampMacro(Bounces, int, 1, 16);
  vtkGetMacro(Bounces, int);
  /// nee: a hemisphere hit closer than this times its element's size bounces once more
  /// instead of reading the radiosity solution there (0: never).
  vtkSetClampMacro(NearFactor, double, 0.0, 1000.0);
  vtkGetMacro(NearFactor, double);
  /// nee: how a hemisphere hit reads the radiosity solution on its leaf: 0 the leaf's average
  /// (flat), 1 the average plus a limited linear term through its corners, which integrates to
  /// 0 over the leaf, the corners from the neighbouring leaves (linear), 2 the same with the
  /// corners from a point gather over the leaf's links (gathered, the default).
  vtkSetClampMacro(Read, int, 0, 2);
  vtkGetMacro(Read, int);
  /// nee: probability that a hit continues the path instead of reading the radiosity
  /// solution, which then serves as a control variate: the image converges to the
  /// path-traced one, free of the solution's bias (0: off, the default).
  vtkSetClampMacro(UnbiasedProbability, double, 0.0, 0.9);
  vtkGetMacro(UnbiasedProbability, double);
  /// nee, mis: sample an emitter by area, not solid angle, beyond this many of its radii
  /// (0: never; default 2).
  vtkSetClampMacro(LightAreaBeyond, double, 0.0, 1e6);
  vtkGetMacro(LightAreaBeyond, double);
  /// nee: control variates for the hemisphere sample from up to this many fully visible links
  /// per leaf, integrated analytically (0: none).
  vtkSetClampMacro(ControlTerms, int, 0, 1024);
  vtkGetMacro(ControlTerms, int);
  /// nee: hemisphere samples of L - Le per gather sample, against one emitter sample
  /// (default 4; 1: the paper's one).
  vtkSetClampMacro(IndirectSamples, int, 1, 1024);
  vtkGetMacro(IndirectSamples, int);
  /// nee: guide the hemisphere sample by the solution's L - Le, measured per element with this
  /// many rays per gather sample expected there (0: the cosine hemisphere; default 0.1), on at
  /// most GuideCells x GuideCells cells (default 16), GuideFloor of the density even (0.25).
  vtkSetClampMacro(Guide, double, 0.0, 1000.0);
  vtkGetMacro(Guide, double);
  vtkSetClampMacro(GuideCells, int, 2, 64);
  vtkGetMacro(GuideCells, int);
  vtkSetClampMacro(GuideFloor, double, 1e-9, 1.0);
  vtkGetMacro(GuideFloor, double);
  ///@}

  ///@{
  /// Camera used when no vtkCamera is set and the input has no scene camera (or
  /// UseSceneCamera is off). FovY is the vertical field of view in degrees.
  vtkSetVector3Macro(Eye, double);
  vtkGetVector3Macro(Eye, double);
  vtkSetVector3Macro(Target, double);
  vtkGetVector3Macro(Target, double);
  vtkSetVector3Macro(Up, double);
  vtkGetVector3Macro(Up, double);
  vtkSetClampMacro(FovY, double, 0.01, 179.0);
  vtkGetMacro(FovY, double);
  vtkSetMacro(UseSceneCamera, vtkTypeBool);
  vtkGetMacro(UseSceneCamera, vtkTypeBool);
  vtkBooleanMacro(UseSceneCamera, vtkTypeBool);
  ///@}

  ///@{
  /// A vtkCamera to render from (takes precedence); nullptr to use the properties.
  void SetCamera(vtkCamera* camera);
  vtkGetObjectMacro(Camera, vtkCamera);
  ///@}

  /// Includes the vtkCamera's modification time.
  vtkMTimeType GetMTime() override;

  /// Times the solution was rebuilt from the inputs (restore), for tests and diagnostics.
  vtkGetMacro(RestoreCount, int);

protected:
  vtkRGGather();
  ~vtkRGGather() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestUpdateExtent(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Estimator = NEXT_EVENT;
  int Method = METHOD_B;
  int Colour = COLOUR_BALANCE;
  int Spp = 16;
  int HitSamples = 1;
  int Seed = 1;
  int Width = 256;
  int Height = 256;
  int Threads = 0;
  double OccludedWeight = 0.1;
  int LinkCandidates = 0;
  int MaxRejection = 16;
  int NeeSumLimit = 8;
  double MisHemisphere = 0.5;
  int Bounces = 1;
  double NearFactor = 0.0;
  int Read = 2;
  double UnbiasedProbability = 0.0;
  int ControlTerms = 0;
  int IndirectSamples = 4;
  double Guide = 0.1;
  int GuideCells = 16;
  double GuideFloor = 0.25;
  double LightAreaBeyond = 2.0;
  // rg::Camera's defaults (no scene's in particular).
  double Eye[3] = { 0.0, 0.0, 0.0 };
  double Target[3] = { 0.0, 0.0, 1.0 };
  double Up[3] = { 0.0, 1.0, 0.0 };
  double FovY = 40.0;
  vtkTypeBool UseSceneCamera = 1;
  vtkCamera* Camera = nullptr;
  int RestoreCount = 0;

private:
  vtkRGGather(const vtkRGGather&) = delete;
  void operator=(const vtkRGGather&) = delete;
  std::unique_ptr<vtkRGGatherCache> Cache;
};

#endif
