#include "radiosity/Radiosity.h"
#include "Error.h"
#include "Options.h"
#include "geometry/FormFactor.h"
#include "geometry/RayScene.h"
#include "radiosity/Shaft.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <limits>
#include <numeric>
#include <sys/resource.h>
#include <unistd.h>
#include <cstdio>

namespace rg {

const char* visClassName(VisClass c) {
  switch (c) {
    case VisClass::Full: return "full";
    case VisClass::Partial: return "partial";
    default: return "occluded";
  }
}

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
} // namespace

RadiositySolver::RadiositySolver(const PatchMesh& mesh, RadiosityOptions opt)
    : mesh_(mesh), opt_(std::move(opt)), sol_(mesh) {
  if (mesh.patches.empty()) throw Error("radiosity: the mesh has no patches");
  validate(opt_);  // the option table's ranges (Options.h)

  std::vector<Polygon> polys;
  polys.reserve(mesh.patches.size());
  sol_.elements_.reserve(mesh.patches.size() * 4);
  double totalArea = 0;
  for (size_t i = 0; i < mesh.patches.size(); ++i) {
    const Patch& p = mesh.patches[i];
    polys.push_back(p.poly);
    Element e;
    e.poly = p.poly;
    e.normal = p.normal;
    e.area = p.area;
    e.patch = static_cast<int>(i);
    const Material& m = mesh.materials.at(p.material);
    e.rho = m.reflectance;
    e.Le = m.emission;
    e.L = m.emission;
    sol_.elements_.push_back(e);
    totalArea += p.area;
    stats_.emittedPower += kPi * m.emission.sum() * p.area;
    threshold_ += kPi * m.emission.maxc() * p.area;
  }
  stats_.hasEmitter = stats_.emittedPower > 0;
  stats_.patches = static_cast<int>(mesh.patches.size());
  using C = RadiosityOptions::Clustering;
  if (opt_.clustering == C::On ||
      (opt_.clustering == C::Auto && stats_.patches >= RadiosityOptions::kAutoClusterPatches))
    sol_.clusters_ = ClusterTree(mesh);
  stats_.clusters = sol_.clusters_.size();
  if (!sol_.clusters_.empty()) {
    exposurePairs_ = std::vector<std::atomic<uint64_t>>(mesh.patches.size());
    exposureSeen_ = std::vector<std::atomic<uint64_t>>(mesh.patches.size());
  }
  sol_.pullClusters();
  threshold_ *= opt_.eps;
  if (opt_.memoryLimitGiB > 0) {
    memoryBudget_ = opt_.memoryLimitGiB * double(1ull << 30);
  } else {
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    memoryBudget_ = pages > 0 && page > 0 ? 0.75 * double(pages) * double(page) : HUGE_VAL;
  }
  minArea_ = opt_.minAreaRel * totalArea;
  sol_.rays_ = std::make_shared<const RayScene>(polys);
  sol_.buildFrames();
  shaft_ = std::make_unique<ShaftTester>(polys);
}

RadiositySolver::~RadiositySolver() = default;

bool RadiositySolver::report(double f, const char* phase) {
  lastFraction_ = f;
  lastPhase_ = phase;
  if (opt_.progress && !opt_.progress(std::clamp(f, 0.0, 1.0), phase)) return false;
  return true;
}

RGB RadiositySolver::pushPull(int e, const RGB& down, const RGB& downE, const RGB& downC) {
  Element& el = sol_.elements_[e];
  const RGB linC = linCluster_.empty() ? RGB(0.0) : linCluster_[size_t(e)];
  const RGB linE = linEmit_.empty() ? RGB(0.0) : linEmit_[size_t(e)];
  const RGB in = down + (el.Lin - linC - linE), inE = downE + linE, inC = downC + linC;
  if (el.isLeaf()) {
    el.L = el.Le + el.rho * (in * closureScale(e, false) + inE * closureScale(e, true) + inC);
    return el.L;
  }
  RGB sum(0.0);
  for (int k = 0; k < 4; ++k) {
    const int c = el.firstChild + k;
    RGB lc = pushPull(c, in, inE, inC);
    sum += lc * (sol_.elements_[c].area / el.area);
  }
  el.L = sum;
  return sum;
}

RGB RadiositySolver::leafGather(int e) const { return leafGather(e, false) + leafGather(e, true); }

RGB RadiositySolver::leafGather(int e, bool emitters) const {
  const auto& el = sol_.elements_;
  RGB r(0.0), em(0.0), c(0.0);
  for (int a = e; a >= 0; a = el[size_t(a)].parent) {
    const RGB lc = linCluster_.empty() ? RGB(0.0) : linCluster_[size_t(a)];
    const RGB le = linEmit_.empty() ? RGB(0.0) : linEmit_[size_t(a)];
    r += el[size_t(a)].Lin - lc - le;
    em += le;
    c += lc;
  }
  return emitters ? em * closureScale(e, true) : r * closureScale(e, false) + c;
}

double RadiositySolver::patchPower() const {
  double P = 0;
  for (int p = 0; p < stats_.patches; ++p) P += kPi * sol_.elements_[p].L.sum() * sol_.elements_[p].area;
  return P;
}

void RadiositySolver::sweep() {
  const int ne = static_cast<int>(sol_.elements_.size());
  if (!sol_.clustered()) linCluster_.clear();
  else if (linCluster_.size() != size_t(ne)) linCluster_.assign(size_t(ne), RGB(0.0));
  if (linEmit_.size() != size_t(ne)) linEmit_.assign(size_t(ne), RGB(0.0));
  tbb::parallel_for(0, ne, [&](int e) {
    RGB g(0.0), ge(0.0), gc(0.0);
    const Vec3 centroid = sol_.clustered() ? sol_.sourceCentroid(e) : Vec3(0.0);
    for (int i = sol_.linkOffset_[size_t(e)]; i < sol_.linkOffset_[size_t(e) + 1]; ++i) {
      const Link& l = sol_.links_[i];
      if (l.fromCluster()) {
        gc += sol_.clusterRadianceSeen(clusterOfRef(l.source), centroid, sol_.elements_[e].normal) * l.transport();
      } else {
        const Element& src = sol_.elements_[l.source];
        (src.Le.maxc() > 0 ? ge : g) += src.L * l.transport();
      }
    }
    if (!detailR_.empty()) {
      g += detailR_[size_t(e)];
      ge += detailE_[size_t(e)];
    }
    sol_.elements_[e].Lin = g + ge + gc;
    if (!linCluster_.empty()) linCluster_[size_t(e)] = gc;
    linEmit_[size_t(e)] = ge;
  });
  if (sol_.clusterReceiverLinks() > 0) {
    sol_.gatherClusterReceivers(perPatch_);
    for (int p = 0; p < stats_.patches; ++p) {
      sol_.elements_[size_t(p)].Lin += perPatch_[size_t(p)];
      linCluster_[size_t(p)] += perPatch_[size_t(p)];
    }
  }
  tbb::parallel_for(0, stats_.patches, [&](int p) { pushPull(p, RGB(0.0), RGB(0.0), RGB(0.0)); });
  sol_.pullClusters();
  stats_.totalPower = patchPower();
}

// The tolerance of the solves between refinement passes (RadiositySolver::solve).
constexpr double kSteerTolerance = 1e-3;

std::string RadiositySolver::divergenceMessage(double power, double most, int sweeps) const {
  // The leaf whose links gather the most: the sum of F vis over its own links and its
  // ancestors' (with the closure's scale on element sources), which is at most 1 for exact form
  // factors and visibility.
  const auto& el = sol_.elements_;
  double worst = 0;
  int at = -1;
  for (size_t i = 0; i < el.size(); ++i) {
    if (!el[i].isLeaf()) continue;
    double fromElements = 0, fromClusters = 0;
    for (int a = int(i); a >= 0; a = el[size_t(a)].parent)
      for (int k = sol_.linkOffset_[size_t(a)]; k < sol_.linkOffset_[size_t(a) + 1]; ++k) {
        const Link& l = sol_.links_[size_t(k)];
        (l.fromCluster() ? fromClusters : fromElements) += l.transport();
      }
    const double S = fromElements * closureScale(int(i), false) + fromClusters;
    if (S > worst) { worst = S; at = int(i); }
  }
  char msg[768];
  std::snprintf(msg, sizeof msg,
                "radiosity: the solution diverges: after %d sweeps its power is %.3g W, past ten times the "
                "most it can be (emitted / (1 - largest reflectance) = %.3g W). Some receivers gather more "
                "light than surrounds them; the one that gathers most, patch %d (an element of area %.3g, "
                "reflectance %.3g), has form factors summing to %.3g, where 1 is the most there can be: "
                "overlapping or coincident surfaces facing it? (Faces repeated exactly are dropped when the "
                "scene is meshed.)",
                sweeps, power, most, at >= 0 ? el[size_t(at)].patch : -1, at >= 0 ? el[size_t(at)].area : 0.0,
                at >= 0 ? el[size_t(at)].rho.maxc() : 0.0, worst);
  return msg;
}

// What a solve over new links needs first: the closure scales (RadiosityOptions::closure) and
// the patches' exposure.
void RadiositySolver::prepareSolve(bool last) {
  if (!last && steerClosure_ && closurePieces() > opt_.steerClosurePieces) {
    // Past this much work the steering solves go without the correction (the oracle needs no
    // more) and the last one evaluates it afresh, once per pair, keeping nothing.
    std::vector<OwnFormFactors>().swap(ownFF_);
    steerClosure_ = false;
  }
  if (last || steerClosure_) {
    computeClosure(!last);
  } else {
    closureR_.clear();
    closureE_.clear();
  }
  if (!exposurePairs_.empty()) {
    // Each patch's exposure: the fraction of the facing shadow-ray pairs with an end on it that
    // were unblocked, over every link evaluated so far (integer counts: the same for any thread
    // count). A ceiling tile behind a lamp gets 0 however its links are clustered.
    std::vector<double> e(exposurePairs_.size(), 1.0);
    for (size_t p = 0; p < e.size(); ++p) {
      const uint64_t n = exposurePairs_[p].load();
      if (n > 0) e[p] = double(exposureSeen_[p].load()) / double(n);
    }
    sol_.exposure_ = std::move(e);
  }
}

// Jacobi sweeps L <- Le + rho * gather(L), with push-pull. Started from below (L = Le, or a
// coarser solution), the sweeps raise L by changes that shrink by a factor q per sweep,
// q -> rho_max in a closed scene. The last change alone says little when q is near 1 (with
// rho = 0.999 a change of 1e-5 leaves an error of 1e-2), so:
//  - the error left is estimated from the geometric tail, change / (1 - q), with q measured from
//    the last two changes; the solve stops when that estimate is below the tolerance;
//  - when q is steady and above 0.7, the slowest mode is extrapolated to its limit at once:
//    L += (L - L_before) * q / (1 - q) (Aitken's delta-squared step on every element, exact for
//    a uniform furnace), and the sweeps go on from there.
void RadiositySolver::solveSystem(double tol, bool last, bool keepClosure) {
  sol_.buildIndex();
  if (!keepClosure) prepareSolve(last);
  sol_.pullClusters();
  auto& el = sol_.elements_;
  std::vector<RGB> before(el.size());
  double lastRel = -1, lastQ = -1;
  double rhoMax = 0;
  for (int p = 0; p < stats_.patches; ++p) rhoMax = std::max(rhoMax, el[size_t(p)].rho.maxc());
  const double powerBound = rhoMax < 1 ? 10 * stats_.emittedPower / (1 - rhoMax) : HUGE_VAL;
  for (int it = 0; it < opt_.maxIterations; ++it) {
    for (size_t i = 0; i < el.size(); ++i) before[i] = el[i].L;
    sweep();
    // The change of the leaves' radiance, area-weighted L1 over channels, relative to the same
    // norm of L: unlike the change of total power it sees modes that move power from one
    // place to another (a uniform extrapolation step can create those).
    double dl = 0, norm = 0;
    for (size_t i = 0; i < el.size(); ++i) {
      if (!el[i].isLeaf()) continue;
      const RGB d = el[i].L - before[i];
      dl += el[i].area * (std::abs(d.r) + std::abs(d.g) + std::abs(d.b));
      norm += el[i].area * (std::abs(el[i].L.r) + std::abs(el[i].L.g) + std::abs(el[i].L.b));
    }
    const double rel = norm > 0 ? dl / norm : 0.0;
    stats_.iterations++;
    stats_.lastRelChange = rel;
    if (!report(lastFraction_, "solve")) throw Error("radiosity: aborted", ErrorKind::Aborted);
    const double q = lastRel > 0 ? rel / lastRel : 0.0;
    // Light reflected at most rho_max per bounce gives a total power of at most
    // P_emitted / (1 - rho_max). Past ten times that the solve diverges (a receiver gathers more
    // than surrounds it: coincident surfaces), and going on would end in 1e13, then inf and NaN.
    // (Transient growth is no proof: without the closure correction a rho = 0.99 furnace's
    // changes grow for a while and it still converges, at 3.4 times the exact power.)
    const double power = patchPower();
    if (!(power <= powerBound)) throw Error(divergenceMessage(power, powerBound / 10, it + 1), ErrorKind::Input);
    lastRel = rel;
    // q is known from the second sweep of a sequence on: one change alone (the first sweep, or
    // the first after an extrapolation, whose change is (1 - q) times its overshoot) says nothing.
    stats_.errorEstimate = q > 0 && q < 1 ? rel / (1 - q) : std::numeric_limits<double>::infinity();
    // (1e-15: the change is at the rounding of the power sum, where q says nothing.)
    if (stats_.errorEstimate < tol || rel <= 1e-15) { stats_.converged = true; return; }
    if (q > 0.7 && q < 1 && lastQ > 0 && std::abs(q - lastQ) < 0.1 * (1 - q)) {
      const double f = q / (1 - q);
      for (size_t i = 0; i < el.size(); ++i) el[i].L += (el[i].L - before[i]) * f;
      sol_.pullClusters();
      stats_.totalPower = patchPower();
      stats_.extrapolations++;
      lastRel = lastQ = -1;  // the changes start a new sequence
      continue;
    }
    lastQ = q;
  }
  stats_.converged = false;
}

void RadiositySolver::solve() {
  tbb::task_arena arena(opt_.threads > 0 ? opt_.threads : tbb::task_arena::automatic);
  arena.execute([&] {
    auto t0 = Clock::now();
    auto t = Clock::now();
    buildInitialLinks();
    stats_.timeInitialLinks = since(t);
    t = Clock::now();
    stats_.totalPower = 0;
    // Between refinement passes the radiance only steers the oracle, which compares it with a
    // threshold: an error of kSteerTolerance moves no decision that matters, and the last solve
    // (below) converges to the tolerance asked for. Each solve starts from the one before.
    const double steer = std::max(opt_.tolerance, kSteerTolerance);
    solveSystem(steer, false);
    stats_.timeSolve += since(t);
    for (int pass = 0; pass < opt_.maxRefinePasses; ++pass) {
      bool changed = false;
      t = Clock::now();
      refinePass(changed);
      stats_.timeRefine += since(t);
      stats_.refinePasses++;
      if (!changed) break;
      // (RadiosityOptions::refineStop: the last solve below still converges the radiance.)
      if (double(splits_) < opt_.refineStop * double(sol_.links_.size())) break;
      t = Clock::now();
      solveSystem(steer, false);
      stats_.timeSolve += since(t);
    }
    // The last solve, to the tolerance, from the radiance of the one before (which also gives
    // the closure its weights), with the closure correction always (the steering solves apply
    // it only below RadiosityOptions::steerClosurePieces), so it takes few sweeps.
    t = Clock::now();
    solveSystem(opt_.tolerance, true);
    stats_.timeSolve += since(t);
    // (Only from a converged radiance: a solve held to a few sweeps, maxIterations, stays so.)
    if (opt_.sourceDetail == RadiosityOptions::SourceDetail::On && stats_.converged) {
      const double before = stats_.totalPower;
      t = Clock::now();
      computeSourceDetail();
      stats_.timeSourceDetail = since(t);
      t = Clock::now();
      solveSystem(opt_.tolerance, true, true);
      stats_.timeSolve += since(t);
      if (before > 0) stats_.sourceDetailChange = stats_.totalPower / before - 1;
    }
    sol_.buildIndex();
    if (sol_.clustered()) sol_.updateClusterDeviation();  // current for the solution's users
    std::vector<OwnFormFactors>().swap(ownFF_);
    stats_.timeTotal = since(t0);
  });
  report(1.0, "done");
  stats_.elements = static_cast<int>(sol_.elements_.size());
  stats_.links = static_cast<int>(sol_.links_.size());
  stats_.leaves = 0;
  stats_.maxLevel = 0;
  for (const auto& e : sol_.elements_) {
    if (e.isLeaf()) stats_.leaves++;
    stats_.maxLevel = std::max(stats_.maxLevel, e.level);
  }
  stats_.linksFull = stats_.linksPartial = stats_.linksOccluded = 0;
  stats_.clusterLinks = static_cast<int>(sol_.clusterLinks());
  stats_.clusterReceiverLinks = static_cast<int>(sol_.clusterReceiverLinks());
  struct rusage ru {};
  if (getrusage(RUSAGE_SELF, &ru) == 0) stats_.peakMemoryBytes = double(ru.ru_maxrss) * 1024.0;  // Linux: KiB
  for (const auto& l : sol_.links_)
    (l.cls == VisClass::Full ? stats_.linksFull
                             : (l.cls == VisClass::Partial ? stats_.linksPartial : stats_.linksOccluded))++;
  // (What the links take, not the store's capacity: the room refinePass reserves beyond them is
  // never written, so never resident.)
  stats_.linkStoreBytes = double(sol_.links_.size() * sizeof(Link) + sol_.linkOffset_.size() * sizeof(int));
  stats_.elementStoreBytes = double(sol_.elements_.capacity() * sizeof(Element));
}

RadiosityStats statsOf(const RadiositySolution& sol) {
  RadiosityStats st;
  st.patches = sol.patches();
  st.elements = static_cast<int>(sol.elements().size());
  st.links = static_cast<int>(sol.links().size());
  for (const Element& e : sol.elements()) {
    st.leaves += e.isLeaf();
    st.maxLevel = std::max(st.maxLevel, e.level);
    if (e.parent < 0) st.emittedPower += kPi * e.Le.sum() * e.area;
    if (e.isLeaf()) st.totalPower += kPi * e.L.sum() * e.area;
  }
  for (const Link& l : sol.links()) {
    st.linksFull += l.cls == VisClass::Full;
    st.linksPartial += l.cls == VisClass::Partial;
    st.linksOccluded += l.cls == VisClass::Occluded;
  }
  st.hasEmitter = st.emittedPower > 0;
  st.clusters = sol.clusters().size();
  st.clusterLinks = static_cast<int>(sol.clusterLinks());
  st.clusterReceiverLinks = static_cast<int>(sol.clusterReceiverLinks());
  st.linkStoreBytes = double(sol.links().size() * sizeof(Link));
  st.elementStoreBytes = double(sol.elements().size() * sizeof(Element));
  st.converged = true;
  return st;
}

} // namespace rg
