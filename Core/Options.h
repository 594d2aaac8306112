#pragma once
// The one options surface: every user-facing option of the mesh, solve and gather stages,
// declared once, here. Each entry names the field, its command-line spelling, its VTK / ParaView
// property, its help, and its valid range or choices; the default is the field's initialiser in
// the options struct. Everything else reads this table:
//   - the CLI binds its options to the fields with it (Apps/radgather.cpp: CliBinder);
//   - rg::validate() checks a filled-in struct against it (the solver and the gather call it, so a
//     VTK filter and the CLI refuse the same values with the same message);
//   - `radgather options` prints it as JSON (optionsJson()), and Python.options_surface checks
//     the ParaView XML (names, defaults, ranges, choices) and the VTK setters against that JSON.
// A visitor V has three members:
//   template <class T> void number(const OptionInfo&, T& field);       // int, uint64_t, double
//   template <class E> void choice(const OptionInfo&, E& field, const std::vector<std::pair<std::string, E>>&);
// (number's range is info.lo..info.hi, with info.loOpen for "> lo").
#include "gather/Estimator.h"
#include "gather/Gather.h"
#include "radiosity/Radiosity.h"
#include "scene/Meshing.h"

#include <limits>
#include <string>
#include <utility>
#include <vector>

namespace rg {

struct OptionInfo {
  const char* name;  ///< command line: --name
  const char* vtk;   ///< VTK filter property and ParaView XML property (Set<vtk>, Get<vtk>)
  const char* help;
  double lo = 0, hi = 0;
  bool loOpen = false;  ///< the range is lo < x <= hi (else lo <= x <= hi)
};

constexpr double kNoLimit = std::numeric_limits<double>::infinity();

template <class V> void visitOptions(MeshOptions& o, V& v) {
  v.number(OptionInfo{"patch-size", "PatchSize", "longest patch edge in scene units (0: as input)", 0, kNoLimit},
           o.maxEdge);
  v.number(OptionInfo{"contact-gap", "ContactGap",
                      "cut into a face the edges of objects resting on it within this distance of its plane, "
                      "relative to the scene size (0: off)",
                      0, 1},
           o.contactGap);
}

template <class V> void visitOptions(RadiosityOptions& o, V& v) {
  using Oracle = RadiosityOptions::Oracle;
  v.number(OptionInfo{"eps", "Eps", "refinement threshold, relative to the emitted power (large: no refinement)", 0,
                      kNoLimit, true},
           o.eps);
  v.number(OptionInfo{"min-area", "MinArea", "smallest element area, relative to the scene area", 0, 1},
           o.minAreaRel);
  v.number(OptionInfo{"vis-rays", "VisRays", "shadow rays per link", 1, 255}, o.visRays);
  v.number(OptionInfo{"quad-order", "QuadOrder", "Gauss points per dimension for form factors (3 more, at most 8, for near pairs)", 1, 8}, o.quadOrder);
  v.choice(OptionInfo{"oracle", "Oracle", "refinement oracle: bfa (F*B*A), spread, or error (receiver reflectance x kernel variation)"},
           o.oracle,
           std::vector<std::pair<std::string, Oracle>>{
               {"bfa", Oracle::BFA}, {"spread", Oracle::Spread}, {"error", Oracle::Error}});
  using Clustering = RadiosityOptions::Clustering;
  v.choice(OptionInfo{"clustering", "Clustering",
                      "links from clusters of patches (O(n log n) linking): off, on, auto (on from 1000 patches)"},
           o.clustering,
           std::vector<std::pair<std::string, Clustering>>{
               {"off", Clustering::Off}, {"on", Clustering::On}, {"auto", Clustering::Auto}});
  v.number(OptionInfo{"partial-refine", "PartialRefine",
                      "clustered: a partly visible cluster link refines at this times its bound (1: as any link)", 1,
                      1e6},
           o.partialRefine);
  using ClusterOracle = RadiosityOptions::ClusterOracle;
  v.choice(OptionInfo{"cluster-oracle", "ClusterOracle",
                      "clustered: a partly visible cluster link's bound is raised by its source's radiance deviation "
                      "(deviation) or by its brightest patch (max)"},
           o.clusterOracle,
           std::vector<std::pair<std::string, ClusterOracle>>{{"deviation", ClusterOracle::Deviation},
                                                              {"max", ClusterOracle::Max}});
  v.number(OptionInfo{"memory-limit", "MemoryLimit",
                      "GiB the solver's links and elements may take (0: three quarters of the machine's memory)", 0,
                      1e6},
           o.memoryLimitGiB);
  using Closure = RadiosityOptions::Closure;
  v.choice(OptionInfo{"closure", "Closure",
                      "closure correction: each leaf's gather scaled by its own closure over the hierarchy's (on) or not (off)"},
           o.closure, std::vector<std::pair<std::string, Closure>>{{"off", Closure::Off}, {"on", Closure::On}});
  using RefineOccluded = RadiosityOptions::RefineOccluded;
  v.choice(OptionInfo{"refine-occluded", "RefineOccluded",
                      "links whose shadow rays were all blocked: refined by the oracle at visibility 1/(rays + 2) "
                      "(on), or never (off)"},
           o.refineOccluded,
           std::vector<std::pair<std::string, RefineOccluded>>{{"off", RefineOccluded::Off}, {"on", RefineOccluded::On}});
  using SourceDetail = RadiosityOptions::SourceDetail;
  v.choice(OptionInfo{"source-detail", "SourceDetail",
                      "after the solve, links read a subdivided source's radiance as its parts' average weighted by "
                      "their point form factors from the receiver (on), not its area average (off), and the system is "
                      "solved again"},
           o.sourceDetail,
           std::vector<std::pair<std::string, SourceDetail>>{{"off", SourceDetail::Off}, {"on", SourceDetail::On}});
  v.number(OptionInfo{"tol", "Tolerance", "estimated relative error of the total power left to stop at", 0, 1, true}, o.tolerance);
  v.number(OptionInfo{"seed", "Seed", "random seed (the solve's and the gather's)", 0, 2147483647}, o.seed);
  v.number(OptionInfo{"threads", "Threads", "worker threads (0: all cores)", 0, 1024}, o.threads);
}

/// The estimator's choices, from the registry (gather/Estimator.h).
std::vector<std::pair<std::string, std::string>> estimatorChoices();

/// The gather's own options; its seed and threads are the solve's (visitOptions(RadiosityOptions)),
/// copied by the caller, so that one --seed drives both stages.
template <class V> void visitOptions(GatherOptions& o, V& v) {
  v.number(OptionInfo{"spp", "Spp", "samples per pixel", 1, 1 << 20}, o.spp);
  v.number(OptionInfo{"hit-samples", "HitSamples", "gather samples per camera sample (share its ray and look-ups)",
                      1, 1 << 16},
           o.hitSamples);
  v.number(OptionInfo{"max-rejection", "MaxRejection", "method C: tries before falling back to B", 1, 1 << 20},
           o.maxRejection);
  v.number(OptionInfo{"nee-sum-limit", "NeeSumLimit",
                      "nee: sum over emitters up to this many, else pick one by power", 0, 1 << 30},
           o.neeSumLimit);
  v.number(OptionInfo{"light-area-beyond", "LightAreaBeyond",
                      "nee, mis: sample an emitter (mis: and a link's source) by area, not solid angle, beyond this many of its radii (0: never)",
                      0, 1e6},
           o.lightAreaBeyond);
  v.number(OptionInfo{"occluded-weight", "OccludedWeight",
                      "links: defensive choice weight of links the solver found occluded (relative to F*L)", 0, 1},
           o.occludedWeight);
  v.number(OptionInfo{"link-candidates", "LinkCandidates",
                      "links: resample the link choice from this many candidates by their point contribution "
                      "(0: the table's choice by F vis L, the paper's)",
                      0, 1024},
           o.linkCandidates);
  v.number(OptionInfo{"mis-hemisphere", "MisHemisphere",
                      "mis: probability of the cosine-hemisphere strategy (else links, method B)", 0, 1, true},
           o.misHemisphere);
  v.number(OptionInfo{"bounces", "Bounces",
                      "nee: bounces before reading the radiosity solution (1: the final gather)", 1, 16},
           o.bounces);
  v.number(OptionInfo{"near-factor", "NearFactor",
                      "nee: a hemisphere hit closer than this times its element's size bounces once more instead "
                      "of reading the solution there (0: never)",
                      0, 1e3},
           o.nearFactor);
  using Read = GatherOptions::Read;
  v.choice(OptionInfo{"read", "Read",
                      "nee: a hemisphere hit reads the solution's leaf average (flat), or the average plus a "
                      "linear term fitted through the leaf's corner values, which integrates to 0 over the leaf: "
                      "corners from the neighbouring leaves' averages (linear) or from a point gather over the "
                      "leaf's links, with 16 rays for each partly visible emitter (gathered); the other "
                      "estimators read the average"},
           o.read, std::vector<std::pair<std::string, Read>>{
                       {"flat", Read::Flat}, {"linear", Read::Linear}, {"gathered", Read::Gathered}});
  v.number(OptionInfo{"unbiased", "UnbiasedProbability",
                      "nee: probability that a hit continues the path instead of reading the solution, which then "
                      "serves as a control variate: the image converges to the path-traced one (0: off)",
                      0, 0.9},
           o.unbiased);
  v.number(OptionInfo{"indirect-samples", "IndirectSamples",
                      "nee: hemisphere samples of L - Le per gather sample (the emitters are sampled once)", 1, 1024},
           o.indirectSamples);
  v.number(OptionInfo{"guide", "Guide",
                      "nee: guide the hemisphere sample by the solution's L - Le measured per element, with this many "
                      "rays per gather sample expected there (0: the cosine hemisphere)",
                      0, 1e3},
           o.guide);
  v.number(OptionInfo{"guide-cells", "GuideCells", "nee, guide: most cells per side of an element's grid", 2, 64},
           o.guideCells);
  v.number(OptionInfo{"guide-floor", "GuideFloor",
                      "nee, guide: share of the guided density spread evenly (bounds the weight at 1/floor)", 0, 1,
                      true},
           o.guideFloor);
  v.number(OptionInfo{"control-terms", "ControlTerms",
                      "nee: control variates for the hemisphere sample, from up to this many fully visible links "
                      "per leaf (analytic, no ray; 0: none)",
                      0, 1024},
           o.controlTerms);
  v.choice(OptionInfo{"estimator", "Estimator", "final gather estimator (radgather estimators lists them)"},
           o.estimator, estimatorChoices());
  v.choice(OptionInfo{"method", "Method", "links estimator: A area, B solid angle, C cosine box, D analytic"},
           o.method,
           std::vector<std::pair<std::string, Method>>{
               {"A", Method::A}, {"B", Method::B}, {"C", Method::C}, {"D", Method::D}});
  v.choice(OptionInfo{"colour", "Colour", "links estimator: sum | balance"}, o.colour,
           std::vector<std::pair<std::string, ColourMode>>{{"sum", ColourMode::Sum},
                                                           {"balance", ColourMode::Balance}});
}

/// Empty if x is in the option's range, else the message ("eps (Eps) must be in (0, 1], got 2").
std::string rangeError(const OptionInfo& i, double x);

/// Checks every field against the table; throws rg::Error (input) naming the option, e.g.
/// "eps (Eps) must be in (0, 1], got 2".
void validate(const MeshOptions& o);
void validate(const RadiosityOptions& o);
void validate(const GatherOptions& o);

/// The table as JSON: {"mesh": [...], "solve": [...], "gather": [...]}, each entry with name,
/// vtk, help, type (int, real, choice), default, and lo/hi/lo_open or choices.
std::string optionsJson();

} // namespace rg
