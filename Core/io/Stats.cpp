#include "io/Stats.h"
#include "Error.h"
#include "gather/Gather.h"
#include "scene/Meshing.h"
#include "gather/Estimator.h"
#include "radiosity/Radiosity.h"

#include <nlohmann/json.hpp>
#include <cstdio>
#include <fstream>
#include <sstream>

namespace rg {

std::string summaryText(const SolveReport& r) {
  const MeshReport& m = *r.mesh;
  const RadiosityStats& s = *r.radiosity;
  char buf[4096];
  std::ostringstream o;
  o << "RadGather solve: " << r.scene << "\n";
  std::snprintf(buf, sizeof buf,
                "  mesh      %d input faces -> %d patches (%d quads, %d triangles); %d triangulated,"
                " %d cut along %d contact edges, %d degenerate dropped, %d self-intersecting dropped,"
                " %d duplicates dropped\n",
                m.inputFaces, m.patches, m.quads, m.triangles, m.triangulated, m.imprinted, m.contactEdges,
                m.droppedDegenerate, m.droppedSelfIntersecting, m.droppedDuplicate);
  o << buf;
  std::snprintf(buf, sizeof buf,
                "  hierarchy %d elements (%d leaves, max level %d), %d links (%d full, %d partial,"
                " %d occluded; %d with zero form factor dropped)\n",
                s.elements, s.leaves, s.maxLevel, s.links, s.linksFull, s.linksPartial,
                s.linksOccluded, s.linksZeroDropped);
  o << buf;
  if (s.clusters > 0) {
    std::snprintf(buf, sizeof buf, "  clusters  %d clusters over the patches, %d links from a cluster, %d to a cluster\n",
                  s.clusters, s.clusterLinks, s.clusterReceiverLinks);
    o << buf;
  }
  std::snprintf(buf, sizeof buf,
                "  solve     %d iterations over %d refine passes, last relative change %.2e, error left"
                " %.2e (%s)%s, %llu shadow rays, %llu form factors\n",
                s.iterations, s.refinePasses, s.lastRelChange, s.errorEstimate,
                s.converged ? "converged" : "NOT converged",
                s.extrapolations ? (", " + std::to_string(s.extrapolations) + " extrapolations").c_str() : "",
                (unsigned long long)s.shadowRays,
                (unsigned long long)s.formFactors);
  o << buf;
  if (s.closureMax > s.closureMin) {
    std::snprintf(buf, sizeof buf,
                  "  closure   the leaves' hierarchical closure is %.4f..%.4f of their own (%s), %.3f s\n",
                  s.closureMin, s.closureMax,
                  r.options && r.options->closure == RadiosityOptions::Closure::Off ? "not corrected: --closure off"
                                                                                     : "corrected",
                  s.timeClosure);
    o << buf;
  }
  if (s.timeSourceDetail > 0) {
    std::snprintf(buf, sizeof buf, "  detail    the sources' detail changed the total power by %+.3f%%, %.3f s\n",
                  100 * s.sourceDetailChange, s.timeSourceDetail);
    o << buf;
  }
  std::snprintf(buf, sizeof buf, "  power     emitted %.6g W, total radiant exitance %.6g W%s\n",
                s.emittedPower, s.totalPower,
                s.hasEmitter ? "" : "  (no emitter: the solution is black)");
  o << buf;
  std::snprintf(buf, sizeof buf, "  memory    link store %.2f MiB, element store %.2f MiB, process peak %.1f MiB\n",
                s.linkStoreBytes / 1048576.0, s.elementStoreBytes / 1048576.0, s.peakMemoryBytes / 1048576.0);
  o << buf;
  std::snprintf(buf, sizeof buf,
                "  time      load %.3f s, mesh %.3f s, links %.3f s, refine %.3f s, solve %.3f s,"
                " write %.3f s (%d threads)\n",
                r.timeLoad, r.timeMesh, s.timeInitialLinks, s.timeRefine, s.timeSolve, r.timeWrite,
                r.threads);
  o << buf;
  if (!r.elementsFile.empty()) o << "  wrote     " << r.elementsFile << "\n";
  if (!r.linksFile.empty()) o << "  wrote     " << r.linksFile << "\n";
  if (!r.statsFile.empty()) o << "  wrote     " << r.statsFile << "\n";
  return o.str();
}

std::string statsJson(const SolveReport& r) {
  using nlohmann::json;
  const MeshReport& m = *r.mesh;
  const RadiosityStats& s = *r.radiosity;
  json j;
  j["scene"] = r.scene;
  j["threads"] = r.threads;
  j["mesh"] = {{"input_faces", m.inputFaces},     {"patches", m.patches},
               {"quads", m.quads},                {"triangles", m.triangles},
               {"triangulated", m.triangulated},  {"dropped_degenerate", m.droppedDegenerate},
               {"dropped_self_intersecting", m.droppedSelfIntersecting},
               {"dropped_duplicate", m.droppedDuplicate},
               {"imprinted", m.imprinted},        {"contact_edges", m.contactEdges}};
  j["radiosity"] = {{"elements", s.elements},
                    {"leaves", s.leaves},
                    {"max_level", s.maxLevel},
                    {"links", s.links},
                    {"links_full", s.linksFull},
                    {"links_partial", s.linksPartial},
                    {"links_occluded", s.linksOccluded},
                    {"links_zero_dropped", s.linksZeroDropped},
                    {"clusters", s.clusters},
                    {"cluster_links", s.clusterLinks},
                    {"cluster_receiver_links", s.clusterReceiverLinks},
                    {"peak_memory_bytes", s.peakMemoryBytes},
                    {"iterations", s.iterations},
                    {"refine_passes", s.refinePasses},
                    {"converged", s.converged},
                    {"last_relative_change", s.lastRelChange},
                    {"error_estimate", s.errorEstimate},
                    {"extrapolations", s.extrapolations},
                    {"closure_min", s.closureMin},
                    {"closure_max", s.closureMax},
                    {"time_closure_s", s.timeClosure},
                    {"time_source_detail_s", s.timeSourceDetail},
                    {"source_detail_power_change", s.sourceDetailChange},
                    {"shadow_rays", s.shadowRays},
                    {"form_factors", s.formFactors},
                    {"emitted_power_W", s.emittedPower},
                    {"total_power_W", s.totalPower},
                    {"has_emitter", s.hasEmitter},
                    {"link_store_bytes", s.linkStoreBytes},
                    {"element_store_bytes", s.elementStoreBytes}};
  if (r.options) {
    const RadiosityOptions& o = *r.options;
    j["options"] = {{"eps", o.eps},
                    {"patch_size", r.patchSize},
                    {"oracle", o.oracle == RadiosityOptions::Oracle::BFA
                                   ? "bfa"
                                   : (o.oracle == RadiosityOptions::Oracle::Error ? "error" : "spread")},
                    {"clustering", o.clustering == RadiosityOptions::Clustering::On
                                       ? "on"
                                       : (o.clustering == RadiosityOptions::Clustering::Off ? "off" : "auto")},
                    {"closure", o.closure == RadiosityOptions::Closure::On ? "on" : "off"},
                    {"refine_occluded", o.refineOccluded == RadiosityOptions::RefineOccluded::On ? "on" : "off"},
                    {"source_detail", o.sourceDetail == RadiosityOptions::SourceDetail::On ? "on" : "off"},
                    {"partial_refine", o.partialRefine},
                    {"cluster_oracle", o.clusterOracle == RadiosityOptions::ClusterOracle::Max ? "max" : "deviation"},
                    {"min_area_rel", o.minAreaRel},
                    {"vis_rays", o.visRays},  {"quad_order", o.quadOrder},
                    {"tolerance", o.tolerance}, {"max_iterations", o.maxIterations},
                    {"seed", o.seed}};
  }
  j["time_s"] = {{"load", r.timeLoad},
                 {"mesh", r.timeMesh},
                 {"initial_links", s.timeInitialLinks},
                 {"refine", s.timeRefine},
                 {"solve", s.timeSolve},
                 {"radiosity_total", s.timeTotal},
                 {"write", r.timeWrite}};
  j["files"] = {{"elements", r.elementsFile}, {"links", r.linksFile}};
  return j.dump(2) + "\n";
}

void writeTextFile(const std::string& path, const std::string& text) {
  std::ofstream f(path);
  if (!f) throw Error("cannot write '" + path + "'", ErrorKind::IO);
  f << text;
  f.flush();
  if (!f) throw Error("error while writing '" + path + "'", ErrorKind::IO);
}

std::string gatherSummaryText(const GatherReport& g) {
  const GatherOptions& go = *g.options;
  const GatherStats& gs = *g.stats;
  const EstimatorInfo& e = *g.estimator;
  const bool png = g.pngFile != "none";
  const std::string resampled = go.estimator == "links" && go.linkCandidates > 0
                                    ? ", choice resampled from " + std::to_string(go.linkCandidates) + " candidates"
                                    : std::string();
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "  gather    %s%s%s%s%s, %dx%d, %d spp x %d per hit: %.3f s, %.2f Mrays/s (camera %llu, shadow %llu,"
                " hemisphere %llu, guide %llu; %.2f rays/sample), %llu sampling tables (%.2f MiB)\n"
                "  image     mean radiance (%.4g, %.4g, %.4g), mean per-pixel std error %.4g\n"
                "  wrote     %s%s%s\n",
                go.estimator.c_str(), e.usesMethod ? " method " : "", e.usesMethod ? methodName(go.method) : "",
                e.usesColour ? (go.colour == ColourMode::Sum ? " colour sum" : " colour balance") : "",
                resampled.c_str(), go.width,
                go.height, go.spp, go.hitSamples, gs.timeRender, gs.mraysPerSec, (unsigned long long)gs.cameraRays,
                (unsigned long long)gs.shadowRays, (unsigned long long)gs.hemisphereRays, (unsigned long long)gs.guideRays, gs.raysPerSample(),
                (unsigned long long)gs.tablesBuilt, gs.tableBytes / 1048576.0, gs.mean.r, gs.mean.g, gs.mean.b,
                gs.meanStdErr, g.imageFile.c_str(), png ? ", " : "", png ? g.pngFile.c_str() : "");
  return buf;
}

std::string renderStatsJson(const SolveReport& r, const GatherReport& g) {
  const GatherOptions& go = *g.options;
  const GatherStats& gs = *g.stats;
  nlohmann::json j = nlohmann::json::parse(statsJson(r));
  j["gather"] = {{"estimator", go.estimator},
                 {"method", methodName(go.method)},
                 {"colour", colourName(go.colour)},
                 {"width", go.width},
                 {"height", go.height},
                 {"spp", go.spp},
                 {"hit_samples", go.hitSamples},
                 {"max_rejection", go.maxRejection},
                 {"nee_sum_limit", go.neeSumLimit},
                 {"light_area_beyond", go.lightAreaBeyond},
                 {"occluded_weight", go.occludedWeight},
                 {"link_candidates", go.linkCandidates},
                 {"mis_hemisphere", go.misHemisphere},
                 {"bounces", go.bounces},
                 {"near_factor", go.nearFactor},
                 {"read", go.read == GatherOptions::Read::Flat ? "flat" : go.read == GatherOptions::Read::Linear ? "linear" : "gathered"},
                 {"unbiased", go.unbiased},
                 {"control_terms", go.controlTerms},
                 {"indirect_samples", go.indirectSamples},
                 {"guide", go.guide},
                 {"guide_cells", go.guideCells},
                 {"guide_floor", go.guideFloor},
                 {"seed", go.seed},
                 {"rays", {{"camera", gs.cameraRays}, {"shadow", gs.shadowRays}, {"hemisphere", gs.hemisphereRays}, {"guide", gs.guideRays}}},
                 {"rays_per_sample", gs.raysPerSample()},
                 {"mrays_per_s", gs.mraysPerSec},
                 {"tables_built", gs.tablesBuilt},
                 {"table_bytes", gs.tableBytes},
                 {"mean_radiance", {gs.mean.r, gs.mean.g, gs.mean.b}},
                 {"mean_std_error", gs.meanStdErr}};
  j["time_s"]["render"] = gs.timeRender;
  j["files"]["image"] = g.imageFile;
  j["files"]["png"] = g.pngFile;
  return j.dump(2) + "\n";
}

} // namespace rg
