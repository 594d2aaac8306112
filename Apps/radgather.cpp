// radgather: command-line front end of the RadGather Core.
//   radgather solve SCENE [--eps E] [--out elements.vtp] [--stats stats.json] ...
#include "Error.h"
#include "Meshing.h"
#include "Radiosity.h"
#include "Scene.h"
#include "Stats.h"
#include "VtpWriter.h"

#include <CLI/CLI.hpp>
#include <tbb/info.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <unistd.h>

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct SolveArgs {
  std::string scene;
  std::string out = "elements.vtp";
  std::string links;
  std::string stats;
  double patchSize = 0;
  bool quiet = false;
  rg::RadiosityOptions ro;
};

// One progress line on stderr, rewritten in place when stderr is a terminal.
class ProgressLine {
public:
  explicit ProgressLine(bool on) : on_(on), tty_(isatty(2)) {}
  bool operator()(double f, const char* phase) {
    if (!on_) return true;
    int pct = int(f * 100 + 0.5);
    if (phase == last_ && pct == lastPct_) return true;
    if (!tty_ && phase == last_ && pct < lastPct_ + 25 && pct != 100) return true;
    last_ = phase;
    lastPct_ = pct;
    std::fprintf(stderr, tty_ ? "\r  [%3d%%] %-20s" : "  [%3d%%] %s\n", pct, phase);
    if (tty_ && pct == 100) std::fprintf(stderr, "\n");
    std::fflush(stderr);
    return true;
  }
private:
  bool on_, tty_;
  std::string last_;
  int lastPct_ = -1;
};

int runSolve(SolveArgs& a) {
  rg::SolveReport rep;
  rep.scene = a.scene;
  rep.threads = a.ro.threads > 0 ? a.ro.threads : tbb::info::default_concurrency();
  auto t = Clock::now();
  rg::Scene scene = rg::loadObj(a.scene);
  rep.timeLoad = since(t);
  t = Clock::now();
  rg::MeshOptions mo;
  mo.maxEdge = a.patchSize;
  rg::PatchMesh mesh = rg::meshScene(scene, mo);
  rep.timeMesh = since(t);
  ProgressLine progress(!a.quiet);
  a.ro.progress = [&](double f, const char* ph) { return progress(f, ph); };
  rg::RadiositySolver solver(mesh, a.ro);
  solver.solve();
  t = Clock::now();
  if (!a.out.empty()) { rg::writeElementsVtp(a.out, solver); rep.elementsFile = a.out; }
  if (!a.links.empty()) { rg::writeLinksVtp(a.links, solver); rep.linksFile = a.links; }
  rep.timeWrite = since(t);
  rep.mesh = &mesh.report;
  rep.radiosity = &solver.stats();
  rep.options = &a.ro;
  rep.statsFile = a.stats;
  if (!a.stats.empty()) rg::writeTextFile(a.stats, rg::statsJson(rep));
  std::cout << rg::summaryText(rep);
  return 0;
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"RadGather: hierarchical radiosity with a Monte Carlo final gather"};
  app.require_subcommand(1);
  SolveArgs sa;
  auto* solve = app.add_subcommand("solve", "Mesh and solve a scene with hierarchical radiosity");
  solve->add_option("scene", sa.scene, "OBJ scene (Kd = reflectance, Ke = emitted radiance)")->required();
  solve->add_option("--eps", sa.ro.eps, "refinement threshold, relative to the emitted power")
      ->check(CLI::PositiveNumber)->capture_default_str();
  solve->add_option("--out", sa.out, "elements .vtp (empty: none)")->capture_default_str();
  solve->add_option("--links", sa.links, "links .vtp (lines receiver -> source)");
  solve->add_option("--stats", sa.stats, "stats .json with every figure of the report");
  solve->add_option("--patch-size", sa.patchSize, "longest patch edge in scene units (0: as input)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  solve->add_option("--min-area", sa.ro.minAreaRel, "smallest element area, relative to the scene area")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  solve->add_option("--vis-rays", sa.ro.visRays, "shadow rays per link")->check(CLI::Range(1, 255))->capture_default_str();
  solve->add_option("--quad-order", sa.ro.quadOrder, "Gauss points per dimension for form factors")
      ->check(CLI::Range(1, 8))->capture_default_str();
  solve->add_option("--tol", sa.ro.tolerance, "relative change of total power to stop at")
      ->check(CLI::PositiveNumber)->capture_default_str();
  solve->add_option("--seed", sa.ro.seed, "random seed")->capture_default_str();
  solve->add_option("--threads", sa.ro.threads, "worker threads (0: all cores)")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  solve->add_option("--oracle", sa.ro.oracle, "refinement oracle: bfa (F*B*A) or spread")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, rg::RadiosityOptions::Oracle>{
              {"bfa", rg::RadiosityOptions::Oracle::BFA}, {"spread", rg::RadiosityOptions::Oracle::Spread}},
          CLI::ignore_case));
  solve->add_flag("--quiet", sa.quiet, "no progress line");

  CLI11_PARSE(app, argc, argv);
  try {
    if (*solve) return runSolve(sa);
  } catch (const rg::Error& e) {
    std::fprintf(stderr, "radgather: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "radgather: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
