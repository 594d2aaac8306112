#pragma once
// The per-pixel final gather (Bekaert, Dutre, Willems 1996). For the point x seen through a
// pixel: L(x) = Le(x) + rho(x)/pi * I(x), with I(x) = integral of L~(y) G(x,y) dA_y over the
// scene and L~ the hierarchical radiosity solution (piecewise constant on the leaf elements).
// Every Monte Carlo estimator here is an unbiased estimator of the same I(x).
#include "geometry/Geometry.h"
#include "io/Image.h"
#include "scene/Scene.h"
#include "gather/GatherKernel.h"
#include "gather/LinkMethods.h"
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rg {

class RadiositySolver;
class RadiositySolution;
class IrradianceEstimator;
class RadianceDisplay;
struct EstimatorInfo;


struct GatherOptions {
  /// A name of estimatorRegistry() (gather/Estimator.h): hemisphere, nee, formfactors, links,
  /// flat, gouraud, mis. The default is nee: measured against Mitsuba at 256^2 (the study) it
  /// has the lowest error at equal time on the Cornell box, the occluded room and the office;
  /// the paper's links estimator has 2-3x its error there.
  std::string estimator = "nee";
  Method method = Method::B;
  ColourMode colour = ColourMode::Balance;
  int width = 256, height = 256;
  int spp = 16;             ///< sub-pixel samples (stratified, jittered): camera rays per pixel
  /// Gather samples per camera sample (per hit point x): the camera ray, the point location
  /// and the table look-up are shared by them. Samples per pixel = spp * hitSamples.
  int hitSamples = 1;
  uint64_t seed = 1;
  int threads = 0;          ///< 0: all cores
  int tile = 16;
  int maxRejection = 16;    ///< method C: tries before falling back to B
  /// Defensive weight for links the solver found occluded, relative to F*L: keeps the
  /// estimator unbiased if the solver's rays missed a gap. 0.1: measured against Mitsuba (256^2,
  /// 64 spp), links B's error at 0.01 / 0.1 / 0.3 was 12.3 / 10.9 / 10.9% on the Cornell box and
  /// 9.1 / 8.7 / 8.8% in the occluded room, its worst 1% of pixels 38 / 21 / 19% and 34 / 25 / 25%
  /// of the squared error (links found occluded are visible from parts of their receivers, and
  /// 1/0.01 was their weight there); mis did not change (6.4%, 3.7%).
  double occludedWeight = 0.1;
  /// links: 0 chooses a link from the table, P_j ~ F_pj vis_pj L_j (the paper's choice, by the
  /// form factor averaged over the link's receiver). M > 0 resamples the choice (Talbot's
  /// resampled importance sampling): M candidates from that table mixed with a uniform choice
  /// (a quarter), one of them kept by its point contribution psa(x -> j) vis_j L_j, which is
  /// analytic and casts no ray. The weight stays bounded where F(x -> j) >> F_pj: at creases and
  /// across near-coincident surfaces.
  int linkCandidates = 0;
  /// Next-event estimation sums over all emitter patches up to this many; with more, each
  /// sample picks one emitter with probability proportional to its power.
  int neeSumLimit = 8;
  /// nee, mis: an emitter patch is sampled uniformly in area, not in solid angle, where x is
  /// farther from its centroid than this times its radius (the largest centroid-to-vertex
  /// distance). Both are unbiased; from afar their densities differ little over the patch, and
  /// the solid-angle samplers cost more than a ray. 0: always by solid angle. 2: measured at
  /// 256^2, 64 spp, the same per-pixel noise as solid angle to 3 digits (Cornell box 6.00%,
  /// occluded room 1.81%) with nee's render 1.6x and 1.7x faster.
  double lightAreaBeyond = 2;
  /// mis: the probability of the cosine-hemisphere strategy (else link importance, method B);
  /// the balance heuristic bounds every sample's weight by pi L~ / misHemisphere.
  double misHemisphere = 0.5;
  /// nee: bounces of the gather before it reads the radiosity solution L~ (1: the paper's
  /// final gather). Each further bounce estimates L - Le at the hit by nee again, so the
  /// solution's error reaches the image multiplied by rho once more.
  int bounces = 1;
  /// nee: a hemisphere ray whose hit lies closer than this times the hit element's size (the
  /// square root of its area) bounces once more instead of reading L~ there, up to
  /// kMaxNearBounces times a path. A constant element read from close by carries its average,
  /// not the radiance at the point it is seen from (bright next to the dark foot of a wall).
  /// 0: never.
  double nearFactor = 0;
  /// nee: how a hemisphere hit reads L~ - L~e on its leaf. Flat: the leaf's average (the
  /// paper's). Linear: the average plus a limited linear term fitted through the leaf's corner
  /// values (GatherKernel::enableLinearRead), which integrates to 0 over the leaf, so a leaf
  /// seen whole from afar gives what flat gives, while one seen from close by gives the radiance
  /// where it is seen, not its average. Linear, the default: measured against Mitsuba (256^2,
  /// 256 spp, two seeds) the bias floor fell from 0.939% to 0.902% on the Cornell box, 0.706% to
  /// 0.685% in the occluded room and 0.993% to 0.981% in the office, at the same render time
  /// (wall ratio 0.99). The other estimators ignore it (their hemisphere and link samples read
  /// the leaf's average, as the paper's do).
  /// Gathered (the default since 2026-12-23): linear, with each corner's value from a point
  /// gather over the leaf's links (GatherKernel::cornerRadianceByPointGather: the leaf's average
  /// times the gather's ratio at the corner to the corners' mean, a partly visible
  /// emitter's visibility measured there by 16 rays). A corner on
  /// a crease, a contact or a shadow edge, where the neighbours' averages are one-sided, then
  /// gets the radiance's fall toward it. Measured against Mitsuba (same conditions): the bias
  /// floor 0.902% -> 0.801% on the Cornell box, 0.685% -> 0.627% in the occluded room, 0.981% ->
  /// 0.938% in the office, for 0.11-0.15 s of set-up on 2 threads.
  enum class Read { Flat, Linear, Gathered };
  Read read = Read::Gathered;
  static constexpr int kMaxNearBounces = 2;
  /// nee: the unbiased gather. At each hit where the gather would read L~, it instead
  /// continues the path with this probability P (one more nee bounce, whose own hit is treated
  /// alike) and L~ serves as a control variate: T pi L~r (1 - 1/P) + the continued estimate / P.
  /// The expectation no longer depends on L~, so the image converges to the path-traced one
  /// (Mitsuba's) and the radiosity solution's bias floor is gone, at the price of the
  /// correction's variance, which grows as the solution's error and 1/P. 0 (the default): the
  /// final gather reads L~. A path stops continuing after kMaxUnbiasedBounces bounces (P^200
  /// of a bias at P = 0.9: 7e-10).
  double unbiased = 0;
  static constexpr int kMaxUnbiasedBounces = 200;
  /// nee: control variates for the hemisphere sample of L~ - L~e. Each leaf's table marks up
  /// to this many of its fully visible links, those carrying the most indirect light first;
  /// their sources' average L - Le, integrated analytically over their solid angles (Lambert,
  /// no ray), is added, and subtracted again where the hemisphere ray meets them. Unbiased for
  /// any choice of links; costs a Lambert contour per link per camera hit. 0: none.
  int controlTerms = 0;
  /// nee: hemisphere samples of L~ - L~e per gather sample, each on its own stratum of the
  /// pixel's direction set, against one emitter sample. The emitters' part is stratified over
  /// the pixel and cheap; what is left of nee's noise is the hemisphere's. 4 (the default):
  /// measured at 256^2, 64 spp, one pair of seeds, the render's noise^2 x time fell to 0.38,
  /// 0.41 and 0.45 of one sample's on the Cornell box, the occluded room and the office
  /// (README, Final gather). 1: the paper's NEE.
  int indirectSamples = 4;
  /// nee: radiosity-guided hemisphere (gather/HemisphereGuide.h). The hemisphere sample of
  /// L~ - L~e is drawn from a per-leaf piecewise-constant density on the cosine map's square,
  /// measured once per leaf by rays from over it: guideFloor of the density is even, the rest
  /// follows the measured L~ - L~e. `guide` is the rays spent on a leaf's grid per gather
  /// sample the image is expected to take there (a pre-pass of one camera ray per pixel counts
  /// them), at most 16 per cell of a guideCells x guideCells grid; fewer rays, fewer cells (at
  /// least 4 rays a cell; under 4 x 4 cells, the cosine hemisphere). Leaves that expect too few
  /// samples for a full grid share their ancestor's. 0: the cosine hemisphere. 0.1 (the
  /// default): measured at 256^2, 64 spp, nee's per-image noise fell from 6.04% to 4.24% on the
  /// Cornell box, 1.79% to 1.54% in the occluded room and 1.74% to 1.63% in the office, for 3.5%
  /// more rays.
  double guide = 0.1;
  int guideCells = 16;
  double guideFloor = 0.25;
  Camera camera;
  std::function<bool(double)> progress;  ///< fraction done; return false to abort
};

struct GatherStats {
  uint64_t cameraRays = 0, shadowRays = 0, hemisphereRays = 0;
  uint64_t guideRays = 0;      ///< the guided hemisphere's: its pre-pass and its grids (RayCounts::guide)
  uint64_t samples = 0;        ///< gather samples: pixels * spp * hitSamples
  uint64_t tablesBuilt = 0;
  double tableBytes = 0;
  double timeRender = 0;
  double mraysPerSec = 0;     ///< all rays (camera + shadow + hemisphere + guide) per second
  RGB mean;                   ///< mean radiance over the image
  double meanStdErr = 0;      ///< per-pixel standard error averaged over pixels and channels
  double raysPerSample() const {
    return samples ? double(cameraRays + shadowRays + hemisphereRays + guideRays) / double(samples) : 0.0;
  }
};

/// Pinhole camera: row 0 is the top of the image.
struct PinholeCamera {
  PinholeCamera(const Camera& c, int width, int height);
  /// Unit direction through image position (px, py) in pixels, (0,0) = top-left corner.
  Vec3 direction(double px, double py) const;
  Vec3 eye, forward, right, up;
  double tanHalf = 0, aspect = 1;
  int width, height;
};

/// The final gather over a solved scene: the estimator named by the options (from the
/// registry), the kernel of shared services, and the tile renderer.
class Gatherer {
public:
  Gatherer(const RadiositySolution& solution, GatherOptions opt);
  /// The same over a solver's solution.
  Gatherer(const RadiositySolver& solver, GatherOptions opt);
  ~Gatherer();
  /// The checks the constructor makes on the options alone (estimator name, sizes, samples,
  /// camera), so a caller can refuse bad options before solving. Throws rg::Error.
  static void validate(const GatherOptions& opt);

  /// Render the image (TBB-parallel over tiles; identical for any thread count).
  Image render();
  const GatherStats& stats() const { return stats_; }
  const GatherOptions& options() const { return opt_; }
  const EstimatorInfo& estimator() const { return *info_; }
  const GatherKernel& kernel() const { return *kernel_; }
  /// The estimator is a radiosity display (flat, gouraud): it returns L, not an estimate of I.
  bool isDisplay() const { return display_ != nullptr; }

  /// Whether the estimator plans from the image's expected samples per leaf, and the plan
  /// (IrradianceEstimator::plan); the tile renderer calls them before the image.
  bool wantsCoverage() const;
  /// IrradianceEstimator::directionPairs() (1 for a display).
  int directionPairs() const;
  void plan(const std::vector<float>& samplesPerLeaf) const;

  /// One sample of I(x) = integral L~ G dA at p with the configured estimator (0 for a display).
  RGB irradiance(const GatherPoint& p, SampleContext& c) const;
  /// One sample of L(x) = Le + rho/pi * I at p (a display: the solution's L at p).
  RGB radiance(const GatherPoint& p, SampleContext& c) const;

  /// Leaf element under element e that contains point y (y in e's plane).
  int locateLeaf(int e, const Vec3& y) const { return kernel_->locateLeaf(e, y); }
  /// The exact I(x) when every link of the leaf (and its ancestors) is fully visible.
  RGB analyticIrradiance(const Vec3& x, int leaf) const { return kernel_->analyticIrradiance(x, leaf); }

private:
  const RadiositySolution& s_;
  GatherOptions opt_;
  GatherStats stats_;
  const EstimatorInfo* info_ = nullptr;
  std::unique_ptr<GatherKernel> kernel_;
  std::unique_ptr<IrradianceEstimator> estimator_;
  std::unique_ptr<RadianceDisplay> display_;
};

} // namespace rg
