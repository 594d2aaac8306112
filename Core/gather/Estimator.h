#pragma once
// The final gather's estimators behind one interface, and their one registry.
//
// An IrradianceEstimator gives one unbiased sample of I(x) = integral L~(y) G(x,y) dA_y at a
// gather point; the pixel's radiance is then Le + rho/pi * I. A RadianceDisplay shows the
// radiosity solution itself (it returns L, not an estimate of I).
//
// Adding an estimator: one new file under Core/gather/ that defines its class and its
// EstimatorInfo, and one line in the list of gather/Registry.cpp. The CLI's choices and help,
// vtkRGGather, the ParaView drop-down (checked by a test) and the Python docs read the registry.
#include "gather/GatherKernel.h"
#include <memory>
#include <string>
#include <vector>

namespace rg {

struct GatherOptions;

class IrradianceEstimator {
public:
  virtual ~IrradianceEstimator() = default;
  /// One sample of I(x) at p.
  virtual RGB irradiance(const GatherPoint& p, SampleContext& c) const = 0;
  /// Whether plan() wants the image's expected gather samples per leaf (a pre-pass of one
  /// camera ray per pixel centre finds them).
  virtual bool wantsCoverage() const { return false; }
  /// Before an image: expected gather samples per leaf element (indexed by element id; 0 for
  /// the leaves no pixel centre sees). Deterministic input; called once, before any sample.
  virtual void plan(const std::vector<float>& samplesPerLeaf) const {}
  /// Direction pairs a sample takes from the pixel's stratified set (SampleContext::uh): the
  /// tile renderer stratifies spp * hitSamples * directionPairs() of them over the pixel.
  virtual int directionPairs() const { return 1; }
};

class RadianceDisplay {
public:
  virtual ~RadianceDisplay() = default;
  /// The solution's radiance at p.
  virtual RGB radiance(const GatherPoint& p) const = 0;
};

struct EstimatorInfo {
  const char* name;     ///< the CLI's and the filters' name
  const char* label;    ///< for menus (the ParaView drop-down)
  const char* section;  ///< where the paper describes it
  const char* help;     ///< one line
  bool usesMethod;      ///< reads GatherOptions::method (A-D)
  bool usesColour;      ///< reads GatherOptions::colour
  /// Exactly one of the two factories is set.
  std::unique_ptr<IrradianceEstimator> (*make)(const GatherKernel&, const GatherOptions&);
  std::unique_ptr<RadianceDisplay> (*makeDisplay)(const GatherKernel&, const GatherOptions&);
  /// The link tables choose by F_pj vis_pj (L_j - Le_j): the estimator takes the emitters apart.
  bool indirectTables = false;
};

/// Every estimator, in a fixed order (the index is vtkRGGather's Estimator value).
const std::vector<const EstimatorInfo*>& estimatorRegistry();
/// By name (case-insensitive); throws rg::Error naming the known ones.
const EstimatorInfo& findEstimator(const std::string& name);
/// Index in estimatorRegistry(), or -1.
int estimatorIndex(const std::string& name);
/// "hemisphere, nee, ..." (for messages and help).
std::string estimatorNames();

} // namespace rg
