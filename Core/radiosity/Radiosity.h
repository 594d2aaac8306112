#pragma once
// Hierarchical radiosity (Hanrahan, Salzman, Aupperle 1991): an element quadtree per patch,
// links carrying form factor, visibility and visibility class, brightness-weighted refinement,
// gather + push-pull iterated to convergence. All radiometric state is radiance
// [W m^-2 sr^-1] per RGB channel; radiosity is pi times it.
#include "geometry/Geometry.h"
#include "scene/Meshing.h"
#include "radiosity/Solution.h"
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace rg {

class ShaftTester;
struct RadiosityStats;
/// The figures of a solution that was restored rather than solved (counts, stores, powers).
RadiosityStats statsOf(const RadiositySolution& s);

/// Full: proven unoccluded (all shadow rays passed and the shaft between the two elements is
/// empty; sub-pairs of a full pair inherit it). Partial: anything else with some ray through.
/// Occluded: every shadow ray was blocked (an estimate, not a proof).
struct RadiosityOptions {
  /// Refine a link when its error estimate pi*max_c(L_source)*A_receiver*dF exceeds eps times
  /// the total emitted power (so eps is scale-free). With Oracle::BFA, dF = F (Hanrahan et al.'s
  /// brightness-weighted F*B*A); with Oracle::Spread, dF is the spread of the point form factor
  /// over the receiver for fully visible links and F for partly visible ones.
  /// The default, 5e-5, takes the final gather's bias floor on the Cornell box to about 0.9%
  /// (2e-4: 1.4%; README, Hierarchical radiosity, "The default eps").
  double eps = 5e-5;
  /// Oracle::Error estimates the error of the reflected power rather than the power carried, as
  /// RenderPark's Galerkin solver does: rho_receiver (max channel) times the kernel's variation
  /// over the receiver, the spread for fully visible links and at least F*max(vis, 1 - vis) for
  /// partly visible ones; its cluster links take the same bound as the others, times the
  /// receiver element's reflectance (1 for a receiver cluster).
  enum class Oracle { BFA, Spread, Error } oracle = Oracle::BFA;
  /// Smallest element area, relative to the total scene area.
  double minAreaRel = 1e-5;
  int visRays = 16;        ///< shadow rays per link: a k x k stratified pattern (k = sqrt)
  int quadOrder = 3;       ///< Gauss points per dimension on the receiver, for F
  /// Stop when the estimated relative error of the total power left is below this (the last
  /// relative change over 1 - q, q the measured decay per sweep).
  double tolerance = 1e-5;
  int maxIterations = 200; ///< gather + push-pull sweeps per solve
  int maxRefinePasses = 10;
  /// Refinement ends when a pass splits fewer than this fraction of the links. Each pass after
  /// the first splits only what the radiance solved since the last one moved above the
  /// threshold, a change that shrinks with every pass; a pass that splits almost nothing leaves
  /// a radiance that would steer the next one no differently. On RenderPark's hospital
  /// (structure.mgf at the eps mapped from rpk's, 9.2 M links) the third pass split 0.06% of the
  /// links and the seven after it fewer; stopping after the third saved 13 of 57 sweeps, made 429
  /// fewer links, and left the leaves' radiance 1.01% (area-weighted L1) off a solution at a
  /// quarter of the eps either way. The Cornell box's links are the same. 0: refine until a pass
  /// splits nothing (or maxRefinePasses).
  double refineStop = 1e-3;
  /// GiB the link and element stores may take while solving (0: three quarters of the machine's
  /// physical memory). Past it the solve stops with an I/O error that says how far it got,
  /// rather than the process being killed for its memory.
  double memoryLimitGiB = 0;
  /// Clustering (radiosity/Cluster.h): links may start from clusters of patches, so that the
  /// initial linking is O(n log n) instead of all pairs. Auto: on from kAutoClusterPatches
  /// patches.
  enum class Clustering { Off, On, Auto } clustering = Clustering::Auto;
  static constexpr int kAutoClusterPatches = 1000;
  /// A cluster link that is partly visible is refined at this times its bound: a cluster's
  /// radiance is averaged with the weights of its patches' exposure to the whole scene, not to
  /// the link's receiver, so where visibility and radiance vary together over the source (the
  /// floor in a block's shadow, hidden from the receiver too) the link carries the wrong mean.
  /// Cornell box at 1,281 patches, reflected power against all pairs: -1.24% at 1, -0.61% at 4,
  /// -0.31% at 16 (84 k, 94 k, 124 k links; with ClusterOracle::Max, which was the only one
  /// then); RenderPark's office3 at its mapped eps: 119 s, 135 s, 204 s on 2 threads. What the
  /// factor multiplies is clusterOracle's.
  double partialRefine = 16;
  /// The cluster links' oracle. Max: pi * max(F, Fspread) * A_r * L_max(source), times
  /// partialRefine when partly visible. Deviation: that bound once, plus, when partly visible,
  /// (partialRefine - 1) times the same factor of the source cluster's radiance deviation (and
  /// of its mean for a receiver cluster): a uniform cluster's mean is right whichever of its
  /// patches the receiver sees.
  enum class ClusterOracle { Max, Deviation } clusterOracle = ClusterOracle::Deviation;
  /// Closure correction. A leaf gathers over its own links and its ancestors'; an ancestor's link
  /// carries the form factor averaged over the ancestor, so the leaf's hierarchical closure (the
  /// sum of the unoccluded form factors it gathers with) is not the leaf's own, and a closed
  /// scene's leaves are not bounded by Le/(1 - rho) (a rho = 0.99 furnace gathered to 138.6 for
  /// an exact 100). On: each leaf's gather over element sources is scaled by its own closure
  /// (the same links' form factors evaluated on the leaf, unoccluded) over the hierarchical one,
  /// which makes a closed furnace exact at every leaf and tends to 1 as the hierarchy refines.
  /// Links from clusters are left as they are.
  enum class Closure { Off, On } closure = Closure::On;
  /// A link whose shadow rays were all blocked carries nothing, but a gap the rays missed may
  /// still pass light, and the loss is one-sided: the image darkens (Cornell box, one-bounce
  /// mean 0.990 / 0.996 / 0.997 of Mitsuba's at 4 / 16 / 64 rays a link). On: such a link is
  /// refined like the others, by the oracle with its visibility taken at 1/(n + 2) for its n
  /// blocked rays (Laplace's rule of succession), so a large pair is split and its sub-pairs
  /// tested again. Off: never refined, as before 2026-12-22.
  enum class RefineOccluded { Off, On } refineOccluded = RefineOccluded::On;
  /// Source detail. A link carries its source's area-average radiance, but its receiver sees the
  /// source's parts through a kernel that is largest on the nearest (a ceiling leaf gathering from
  /// a wall weighs the wall's top, by the crease, most), and where the radiance over the source
  /// varies with the kernel the average is off, one way: on the Cornell box the leaves gathered
  /// 0.57-0.63% less from reflecting sources than rays gather from the same solution's leaves, and
  /// every one-bounce image was 0.37% darker than Mitsuba's. On: after the last solve, each
  /// element-source link whose source is subdivided reads the source's radiance as the average
  /// of its parts weighted by their point form factors from the receiver's centroid (Lambert's
  /// formula, unoccluded; down to the leaves, a part beyond kSourceDetailFar of its radii counting
  /// whole); the difference times the link's transport is kept per receiver, and the system is
  /// solved again from its radiance, once (a second round, the detail re-read from the new
  /// radiance, moved that ratio by 5e-5). Off: the average, as before 2026-12-24.
  /// Only after a converged solve.
  enum class SourceDetail { Off, On } sourceDetail = SourceDetail::On;
  static constexpr double kSourceDetailFar = 16;
  /// A link whose detail would pass this share of its source's radiance keeps the average
  /// (radiosity/SourceDetail.cpp says why).
  static constexpr double kSourceDetailTrust = 0.25;
  /// The solves between refinement passes apply the closure correction while its work (over the
  /// leaves below the patches, the element-source links of the leaf and its ancestors) is at most
  /// this; past it only the last solve does, evaluating each (leaf, source) pair once and keeping
  /// none. The solves before the last only steer the oracle; applying it there too lets the last
  /// start near its answer (the office: 25 sweeps, against 39 without), with each pair's form
  /// factor kept between solves: 16 bytes a pair, so the default bounds that cache at 256 MiB.
  /// At their final links: Cornell box 0.83 M, occluded room 1.12 M, office 0.74 M, RenderPark's
  /// office2 clustered 3.5 M; its office3 at the mapped eps 245 M, whose cache outgrew 3 GiB.
  size_t steerClosurePieces = size_t(16) << 20;
  uint64_t seed = 1;
  int threads = 0;         ///< 0: all cores
  /// Progress callback, fraction in [0,1] and a phase name; return false to abort.
  std::function<bool(double, const char*)> progress;
};

struct RadiosityStats {
  int patches = 0, elements = 0, leaves = 0, links = 0, maxLevel = 0;
  int linksFull = 0, linksPartial = 0, linksOccluded = 0;  ///< links kept, by class
  int linksZeroDropped = 0;  ///< candidate links dropped because their form factor is 0
  int clusters = 0;          ///< nodes of the cluster hierarchy (0: not clustered)
  int clusterLinks = 0;      ///< links whose source is a cluster
  int clusterReceiverLinks = 0;  ///< links whose receiver is a cluster
  double peakMemoryBytes = 0;  ///< the process's peak resident set at the end of the solve
  int iterations = 0, refinePasses = 0;
  uint64_t shadowRays = 0, formFactors = 0;
  double linkStoreBytes = 0, elementStoreBytes = 0;
  double emittedPower = 0;     ///< sum over patches of pi*Le*A (sum of channels) [W]
  double totalPower = 0;       ///< sum over leaves of pi*L*A (sum of channels)
  double lastRelChange = 0;
  /// The relative error of the total power left after the last sweep, estimated from the
  /// geometric decay of the changes: change / (1 - q).
  double errorEstimate = 0;
  int extrapolations = 0;  ///< Aitken steps of the slowest mode (reflectance near 1)
  /// The leaves' hierarchical closure over element sources relative to their own (1: exact),
  /// its range over the leaves (what the closure correction, if on, divides out).
  double closureMin = 1, closureMax = 1;
  double timeClosure = 0;  ///< seconds spent computing the leaves' own closure
  double timeSourceDetail = 0;  ///< seconds spent reading the sources' detail (not its solves)
  /// The total power's relative change from the sources' detail.
  double sourceDetailChange = 0;
  bool converged = false;
  bool hasEmitter = false;
  double timeInitialLinks = 0, timeRefine = 0, timeSolve = 0, timeTotal = 0;
};

class RadiositySolver {
public:
  RadiositySolver(const PatchMesh& mesh, RadiosityOptions opt);
  ~RadiositySolver();

  /// Link, refine and solve to convergence. Throws rg::Error if aborted.
  void solve();

  /// The solution (complete after solve(); a saved one is read back with
  /// RadiositySolution::restore, without a solver).
  const RadiositySolution& solution() const { return sol_; }
  const std::vector<Element>& elements() const { return sol_.elements(); }
  const std::vector<Link>& links() const { return sol_.links(); }
  /// Links whose receiver is element e (CSR, valid after solve()).
  std::pair<const Link*, const Link*> linksOf(int e) const { return sol_.linksOf(e); }
  const RadiosityStats& stats() const { return stats_; }
  const RayScene& rayScene() const { return sol_.rayScene(); }
  const RadiosityOptions& options() const { return opt_; }
  const PatchMesh& mesh() const { return mesh_; }
  int patchSourceFace(int patch) const { return mesh_.patches[patch].sourceFace; }

  /// Leaf e's closure scales (RadiosityOptions::closure), for its gather from non-emitting and
  /// from emitting element sources, pushed down from its ancestors and its own (1 when off).
  double closureScale(int e, bool emitters) const {
    const auto& k = emitters ? closureE_ : closureR_;
    return k.empty() ? 1.0 : k[size_t(e)];
  }
  /// What leaf e gathers in the last sweep, with the closure scales applied: its ancestors' and
  /// its own Lin, so that L = Le + rho * leafGather(e) (for tests of the push-pull identity).
  RGB leafGather(int e) const;
  /// The part of leafGather(e) from emitting element sources (`emitters`), or from the others
  /// and from clusters.
  RGB leafGather(int e, bool emitters) const;
  /// One gather + push-pull sweep over the current links (exposed for tests).
  void sweep();              ///< one Jacobi gather + push-pull; updates stats_.totalPower
  double patchPower() const;  ///< sum over patches of pi L A (channels summed)

private:
  void buildInitialLinks();
  void refinePass(bool& changed);
  void evaluate(std::vector<Link>& links);
  void evaluateLink(Link& l) const;
  void evaluateClusterLink(Link& l) const;
  /// Candidate links between the endpoints r and s and their descendants (the dual walk).
  void linkPair(int32_t r, int32_t s, std::vector<Link>& out) const;
  /// Whether the link from receiver r to source s may carry light (for new links).
  bool mayLink(int32_t r, int32_t s) const;
  /// A point on a link endpoint (element or cluster, in proportion to area) and its normal.
  Vec3 samplePoint(int32_t ref, double s1, double s2, Vec3& n, int& patch) const;
  /// One facing shadow-ray pair between patches px and py, for the patches' exposure.
  void countExposure(int px, int py, bool visible) const;
  Bounds endpointBox(int32_t ref) const;
  /// Why a solve whose power passed its bound stops: the leaf whose links gather the most.
  std::string divergenceMessage(double power, double most, int sweeps) const;
  /// Whether cluster link l stays as it is (else its sub-pairs go to `pending`).
  bool refineClusterLink(const Link& l, std::vector<Link>& pending, bool& changed);
  double oracleFactor(const Link& l, const Element& r) const;
  void subdivide(int e);
  /// Throws (ErrorKind::IO) when `links` links and the elements would pass memoryBudget_.
  void checkMemory(size_t links, const char* phase) const;
  size_t splits_ = 0;  ///< links the last refinePass split
  double memoryBudget_ = 0;  ///< bytes (RadiosityOptions::memoryLimitGiB)
  /// Push-pull: what the ancestors gathered from non-emitting elements (`down`), emitting ones
  /// (`downE`) and clusters (`downC`).
  RGB pushPull(int e, const RGB& down, const RGB& downE, const RGB& downC);
  /// Each leaf's closure scale (RadiosityOptions::closure) for the current links, with the form
  /// factors found in ownFF_; those it evaluates are added to it if `keep`.
  void computeClosure(bool keep);
  /// What computeClosure walks: over the leaves below the patches, the element-source links of
  /// the leaf and its ancestors.
  size_t closurePieces() const;
  /// Jacobi sweeps until the estimated relative error of the total power left is below tol. A
  /// steering solve (not `last`) runs with the closure correction while steerClosure_, else
  /// without; the last one always with it.
  /// keepClosure: the closure scales and exposures of the solve before hold (only the sources'
  /// detail changed).
  void solveSystem(double tol, bool last, bool keepClosure = false);
  void prepareSolve(bool last);
  /// detailR_ and detailE_ from the current radiance (RadiosityOptions::sourceDetail).
  void computeSourceDetail();
  bool report(double f, const char* phase);
  double lastFraction_ = 0;          ///< the last report's, repeated between blocks of work
  const char* lastPhase_ = "radiosity";

  const PatchMesh& mesh_;
  RadiosityOptions opt_;
  RadiositySolution sol_;  ///< the elements, links and ray scene being solved
  std::unique_ptr<ShaftTester> shaft_;
  RadiosityStats stats_;
  double minArea_ = 0;
  double threshold_ = 0;
  std::vector<RGB> perPatch_;  ///< the sweep's gather over cluster receivers
  std::vector<RGB> linCluster_;  ///< per element, the part of its Lin from clusters (clustered solves)
  std::vector<RGB> linEmit_;     ///< per element, the part of its Lin from emitting elements
  /// Per element (leaves): own closure over hierarchical, for non-emitting and emitting element
  /// sources (empty: 1).
  std::vector<double> closureR_, closureE_;
  /// Per element (receivers), what source detail adds to its gather from non-emitting and from
  /// emitting element sources (RadiosityOptions::sourceDetail; empty: nothing).
  std::vector<RGB> detailR_, detailE_;
  /// Per element, the unoccluded form factors computeClosure evaluated on it, by source (a patch
  /// p as p, a piece of a patch, element s, as -1 - s), sorted: they depend on geometry alone,
  /// and a leaf keeps its sources' patches through later solves, so each pair is evaluated once
  /// per solve() rather than once per solveSystem(). Freed when solve() ends, or when the
  /// steering solves stop applying the correction (steerClosure_ cleared).
  /// With them, the ReceiverFormFactors tier they were evaluated with (kNoTier: none yet) and the
  /// nearest source ratio that tier was chosen from.
  static constexpr uint8_t kNoTier = 255;
  struct OwnFormFactors {
    std::vector<std::pair<int32_t, double>> values;
    uint8_t tier = kNoTier;
    double nearest = HUGE_VAL;
  };
  std::vector<OwnFormFactors> ownFF_;
  bool steerClosure_ = true;
  /// Per patch (clustered solves): facing shadow-ray pairs with an end on it, and those unblocked.
  mutable std::vector<std::atomic<uint64_t>> exposurePairs_, exposureSeen_;
};

} // namespace rg
