#pragma once
// The reports of the solve and of the gather: one-screen text summaries and a JSON document
// holding every figure, built here once for every front end.
#include <string>

namespace rg {
struct MeshReport;
struct RadiosityStats;
struct RadiosityOptions;
struct GatherOptions;
struct GatherStats;
struct EstimatorInfo;

struct SolveReport {
  std::string scene;
  const MeshReport* mesh = nullptr;
  const RadiosityStats* radiosity = nullptr;
  const RadiosityOptions* options = nullptr;
  double timeLoad = 0, timeMesh = 0, timeWrite = 0;
  double patchSize = 0;  ///< the mesher's longest patch edge (0: input polygons kept)
  int threads = 0;
  std::string elementsFile, linksFile, statsFile;
};

std::string summaryText(const SolveReport& r);
std::string statsJson(const SolveReport& r);

/// What a render adds to its solve report.
struct GatherReport {
  const GatherOptions* options = nullptr;
  const GatherStats* stats = nullptr;
  const EstimatorInfo* estimator = nullptr;
  std::string imageFile, pngFile;  ///< pngFile "none": no preview written
};
/// The gather's lines of the summary (after summaryText of the solve).
std::string gatherSummaryText(const GatherReport& g);
/// statsJson(r) with the gather's settings, rays, statistics, render time and files.
std::string renderStatsJson(const SolveReport& r, const GatherReport& g);
/// Writes text to a file; throws rg::Error on failure.
void writeTextFile(const std::string& path, const std::string& text);
} // namespace rg
