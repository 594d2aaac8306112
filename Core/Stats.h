#pragma once
// The solve report: one-screen text summary and a JSON document holding every figure.
#include <string>

namespace rg {
struct MeshReport;
struct RadiosityStats;
struct RadiosityOptions;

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
/// Writes text to a file; throws rg::Error on failure.
void writeTextFile(const std::string& path, const std::string& text);
} // namespace rg
