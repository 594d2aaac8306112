#pragma once
// The per-pixel final gather (Bekaert, Dutre, Willems 1996). For the point x seen through a
// pixel: L(x) = Le(x) + rho(x)/pi * I(x), with I(x) = integral of L~(y) G(x,y) dA_y over the
// scene and L~ the hierarchical radiosity solution (piecewise constant on the leaf elements).
// Every Monte Carlo estimator here is an unbiased estimator of the same I(x).
#include "Geometry.h"
#include "Image.h"
#include "Scene.h"
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace rg {

class RadiositySolver;
class AliasTable;
struct Rng;
struct Link;

enum class Estimator {
  Hemisphere,       ///< 2.1 cosine-weighted hemisphere, L~ at the hit (paper Fig. 1)
  NextEvent,        ///< 2.2 emitters sampled explicitly + hemisphere for L~ - L~e (Fig. 2)
  FormFactors,      ///< 2.3 sum over the linked elements of L_j F(dA_x -> j) (section 2.1)
  LinkImportance,   ///< 2.4 choose a link j with P_j ~ F_pj L_j, then method A-D (section 3)
  RadiosityFlat,    ///< 2.5 the radiosity solution itself, constant per element
  RadiosityGouraud  ///< 2.5 the radiosity solution interpolated from vertex averages
};
enum class Method { A, B, C, D };  ///< area, solid angle, cosine-box rejection, analytic
enum class ColourMode { Sum, Balance };

const char* estimatorName(Estimator e);
const char* methodName(Method m);
const char* colourName(ColourMode c);
/// Parse names as printed by the functions above (case-insensitive); throw rg::Error.
Estimator parseEstimator(const std::string& s);
Method parseMethod(const std::string& s);
ColourMode parseColour(const std::string& s);

struct GatherOptions {
  Estimator estimator = Estimator::LinkImportance;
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
  /// estimator unbiased if the solver's rays missed a gap.
  double occludedWeight = 0.01;
  /// Next-event estimation sums over all emitter patches up to this many; with more, each
  /// sample picks one emitter with probability proportional to its power.
  int neeSumLimit = 8;
  Camera camera;
  std::function<bool(double)> progress;  ///< fraction done; return false to abort
};

struct GatherStats {
  uint64_t cameraRays = 0, shadowRays = 0, hemisphereRays = 0;
  uint64_t samples = 0;        ///< gather samples: pixels * spp * hitSamples
  uint64_t tablesBuilt = 0;
  double tableBytes = 0;
  double timeRender = 0;
  double mraysPerSec = 0;     ///< all rays (camera + shadow + hemisphere) per second
  RGB mean;                   ///< mean radiance over the image
  double meanStdErr = 0;      ///< per-pixel standard error averaged over pixels and channels
  double raysPerSample() const {
    return samples ? double(cameraRays + shadowRays + hemisphereRays) / double(samples) : 0.0;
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

class Gatherer {
public:
  Gatherer(const RadiositySolver& solver, GatherOptions opt);
  ~Gatherer();
  /// The checks the constructor makes on the options alone (sizes, samples, camera), so a
  /// caller can refuse bad options before solving. Throws rg::Error.
  static void validate(const GatherOptions& opt);

  /// Render the image (TBB-parallel over tiles; identical for any thread count).
  Image render();
  const GatherStats& stats() const { return stats_; }
  const GatherOptions& options() const { return opt_; }

  /// One sample of I(x) = integral L~ G dA at surface point x of leaf element `leaf`
  /// (normal of the element), with the configured estimator. `rays` counts the rays cast.
  /// `stratum`/`strata` stratify the choices over a pixel's samples (0/1: none).
  /// `cache`, if given, keeps the samplers built for x's links across calls at the same x
  /// (call resetHitCache when x changes).
  /// `batch`, if given, defers the shadow rays: their contributions are added to
  /// batch->accum when the batch is flushed (16 at a time, as one Embree packet; call
  /// flushShadows at the end).
  struct HitCache;
  struct ShadowBatch;
  RGB sampleIrradiance(const Vec3& x, int leaf, Rng& rng, int stratum, int strata,
                       const double u[2], uint64_t rays[3], HitCache* cache = nullptr,
                       ShadowBatch* batch = nullptr) const;
  void flushShadows(ShadowBatch& b) const;
  /// Full estimate of L(x) for one sample (Le + rho/pi * I).
  RGB sampleRadiance(const Vec3& x, int leaf, Rng& rng, int stratum, int strata,
                     const double u[2], uint64_t rays[3]) const;
  static std::unique_ptr<HitCache, void (*)(HitCache*)> makeHitCache();
  static void resetHitCache(HitCache& c);

  /// Leaf element under element e that contains point y (y in e's plane).
  int locateLeaf(int e, const Vec3& y) const;
  /// The exact value of I(x) when every link of the leaf (and its ancestors) is fully visible:
  /// sum over their leaf descendants k of L_k * projectedSolidAngle(x -> k). (Used by method D
  /// and the per-pixel form factor estimator.)
  RGB analyticIrradiance(const Vec3& x, int leaf) const;

private:
  struct Table;
  struct PatchFrame;
  void buildPatchFrames();
  void patchParams(int patch, const Vec3& y, double& a, double& b) const;
  const Table& table(int leaf) const;
  RGB estimateLink(const Vec3& x, const Vec3& n, int source, bool full, Method m, Rng& rng,
                   const double* u, uint64_t rays[3], HitCache* cache, double weight,
                   ShadowBatch* batch) const;
  RGB shadowed(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, const RGB& value,
               uint64_t rays[3], ShadowBatch* batch) const;
  RGB sampleTerm(const Vec3& x, const Vec3& n, int source, const Vec3& dir, double& t) const;
  RGB analyticTerm(const Vec3& x, const Vec3& n, int source) const;
  RGB gouraud(const Vec3& x, int leaf) const;
  void buildGouraud();

  const RadiositySolver& s_;
  GatherOptions opt_;
  GatherStats stats_;
  std::vector<int> emitters_;  ///< patches with emission
  std::unique_ptr<AliasTable> emitterTable_;  ///< emitters by power, when there are many
  mutable std::vector<std::unique_ptr<Table>> tables_;
  mutable std::unique_ptr<std::once_flag[]> tableOnce_;
  mutable std::atomic<uint64_t> tablesBuilt_{0};
  mutable std::atomic<uint64_t> tableBytes_{0};
  std::vector<std::array<RGB, 4>> cornerL_;
  std::vector<PatchFrame> frames_;
  struct ElementSampling {
    double childCdf[3] = {0.25, 0.5, 0.75};  ///< cumulative area fractions of children 0..2
    double firstTriangle = 0.5;              ///< quads: area(v0 v1 v2) / area
  };
  std::vector<ElementSampling> sampling_;  ///< Gouraud: radiance at each leaf corner
};

} // namespace rg
