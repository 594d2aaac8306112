// radgather: command-line front end of the RadGather Core.
//   radgather solve  SCENE [--eps E] [--out elements.vtp] [--stats stats.json] ...
//   radgather render SCENE [--estimator links] [--method B] [--spp N] --out image.exr ...
#include "Error.h"
#include "gather/Gather.h"
#include "io/Image.h"
#include "scene/Meshing.h"
#include "radiosity/Radiosity.h"
#include "scene/Scene.h"
#include "scene/SceneExport.h"
#include "io/Stats.h"
#include "io/VtpWriter.h"
#include "io/SolutionFile.h"
#include "gather/Estimator.h"
#include "Options.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/info.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <map>
#include <mutex>
#include <atomic>
#include <csignal>
#include <unistd.h>

namespace {
using Clock = std::chrono::steady_clock;

// SIGINT / SIGTERM ask the long phases to stop at their next progress report: the Core then
// throws an Aborted error, no output file is written, and the exit status is 128 + the signal.
std::atomic<int> gSignal{0};
extern "C" void onSignal(int sig) { gSignal.store(sig); }
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct CommonArgs {
  std::string scene;
  bool quiet = false;
  rg::MeshOptions mo;
  rg::RadiosityOptions ro;
};

struct SolveArgs {
  std::string out = "elements.vtp";
  std::string solution;
  std::string links;
  std::string stats;
};

struct RenderArgs {
  std::string out;
  std::string png;  // default: out with .png
  std::string stats;
  std::string elements;
  std::string solution;        // render this saved solution instead of solving
  std::vector<double> camera;  // 10 numbers
  std::vector<int> size{256, 256};
  double exposure = NAN;
  rg::GatherOptions go;  // bound by the option table; seed and threads come from the solve's
};

// Binds an options struct's fields to a subcommand, from the option table (Options.h): the
// name, help, range or choices and the default are the table's.
struct CliBinder {
  CLI::App* app;
  template <class T> void number(const rg::OptionInfo& i, T& field) {
    app->add_option(std::string("--") + i.name, field, i.help)
        ->check(CLI::Validator(
            [i](std::string& s) {
              char* end = nullptr;
              const double x = std::strtod(s.c_str(), &end);
              if (end == s.c_str() || *end != '\0') return std::string();  // the conversion says why
              return rg::rangeError(i, x);
            },
            "", ""))
        ->capture_default_str();
  }
  template <class E> void choice(const rg::OptionInfo& i, E& field, const std::vector<std::pair<std::string, E>>& c) {
    std::map<std::string, E> m(c.begin(), c.end());
    std::string def, names;
    for (const auto& [name, value] : c) {
      if (value == field) def = name;
      names += (names.empty() ? "{" : ",") + name;
    }
    app->add_option(std::string("--") + i.name, field, i.help)
        ->transform(CLI::CheckedTransformer(m, CLI::ignore_case).description(names + "}"))
        ->default_str(def);
  }
};

// One progress line on stderr, rewritten in place when stderr is a terminal.
class ProgressLine {
public:
  explicit ProgressLine(bool on) : on_(on), tty_(isatty(2)) {}
  bool operator()(double f, const char* phase) {
    if (gSignal.load() != 0) return false;  // interrupted: the Core stops and throws Aborted
    if (!on_) return true;
    std::lock_guard<std::mutex> lock(m_);
    int pct = int(f * 100 + 0.5);
    if (phase == last_ && pct == lastPct_) return true;
    if (!tty_ && phase == last_ && pct < lastPct_ + 25 && pct != 100) return true;
    last_ = phase;
    lastPct_ = pct;
    if (tty_) {
      int bar = pct / 5;
      std::fprintf(stderr, "\r  %-14s [%-20.*s] %3d%%", phase, bar, "####################", pct);
      if (pct == 100) std::fprintf(stderr, "\n");
    } else {
      std::fprintf(stderr, "  %-14s %3d%%\n", phase, pct);
    }
    std::fflush(stderr);
    return true;
  }
private:
  bool on_, tty_;
  std::mutex m_;
  std::string last_;
  int lastPct_ = -1;
};

struct Solved {
  rg::Scene scene;
  rg::PatchMesh mesh;
  std::unique_ptr<rg::RadiositySolver> solver;
  rg::SolveReport rep;
};

// The reader's warnings (skipped input) on stderr: the first 10 and how many more.
void printWarnings(const rg::Scene& scene) {
  for (size_t i = 0; i < scene.warnings.size() && i < 10; ++i)
    std::fprintf(stderr, "radgather: warning: %s\n", scene.warnings[i].c_str());
  const size_t shown = std::min<size_t>(scene.warnings.size(), 10);
  if (scene.warningCount > shown)
    std::fprintf(stderr, "radgather: warning: (%zu warnings in all, %zu shown)\n", scene.warningCount, shown);
}

// What the mesher dropped that changes the scene's light, not only its shape.
void printMeshWarnings(const rg::Scene& scene, const rg::PatchMesh& mesh) {
  const rg::MeshReport& r = mesh.report;
  auto face = [&](int f) {
    const int line = f >= 0 && size_t(f) < scene.faces.size() ? scene.faces[size_t(f)].sourceLine : 0;
    return "input face " + std::to_string(f) + " (line " + std::to_string(line) + ")";
  };
  const std::string w = rg::duplicateFacesWarning(r, face(r.firstDuplicate), face(r.firstDuplicateOf));
  if (!w.empty()) std::fprintf(stderr, "radgather: warning: %s\n", w.c_str());
}

void loadAndSolve(CommonArgs& a, ProgressLine& progress, Solved& s,
                  const std::function<void(const rg::Scene&)>& afterLoad = {}) {
  s.rep.scene = a.scene;
  s.rep.threads = a.ro.threads > 0 ? a.ro.threads : tbb::info::default_concurrency();
  auto t = Clock::now();
  s.scene = rg::loadScene(a.scene);
  s.rep.timeLoad = since(t);
  printWarnings(s.scene);
  if (afterLoad) afterLoad(s.scene);  // e.g. check the render options before solving
  t = Clock::now();
  s.rep.patchSize = a.mo.maxEdge;
  s.mesh = rg::meshScene(s.scene, a.mo);
  s.rep.timeMesh = since(t);
  printMeshWarnings(s.scene, s.mesh);
  a.ro.progress = [&](double f, const char* ph) { return progress(f, ph); };
  s.solver = std::make_unique<rg::RadiositySolver>(s.mesh, a.ro);
  s.solver->solve();
  s.rep.mesh = &s.mesh.report;
  s.rep.radiosity = &s.solver->stats();
  s.rep.options = &a.ro;
}

int runSolve(CommonArgs& c, SolveArgs& a) {
  ProgressLine progress(!c.quiet);
  Solved s;
  loadAndSolve(c, progress, s);
  auto t = Clock::now();
  if (!a.out.empty()) { rg::writeElementsVtp(a.out, s.solver->solution()); s.rep.elementsFile = a.out; }
  if (!a.links.empty()) { rg::writeLinksVtp(a.links, s.solver->solution()); s.rep.linksFile = a.links; }
  if (!a.solution.empty()) rg::writeSolution(a.solution, s.solver->solution(), s.scene.camera);
  s.rep.timeWrite = since(t);
  s.rep.statsFile = a.stats;
  if (!a.stats.empty()) rg::writeTextFile(a.stats, rg::statsJson(s.rep));
  std::cout << rg::summaryText(s.rep);
  return 0;
}

int runRender(CommonArgs& c, RenderArgs& a) {
  if (c.scene.empty() && a.solution.empty()) throw rg::Error("render needs a scene (or --solution S.vtm)");
  rg::GatherOptions& go = a.go;
  go.seed = c.ro.seed;
  go.threads = c.ro.threads;
  if (a.size.size() != 2) throw rg::Error("--size takes W H");
  go.width = a.size[0];
  go.height = a.size[1];
  ProgressLine progress(!c.quiet);
  Solved s;
  auto checkOptions = [&](const rg::Scene& scene) {
    if (!a.camera.empty()) {
      if (a.camera.size() != 10) throw rg::Error("--camera takes 10 numbers: eye(3) target(3) up(3) fovy");
      for (double v : a.camera)
        if (!std::isfinite(v)) throw rg::Error("--camera: numbers must be finite");
      go.camera.eye = rg::Vec3(a.camera[0], a.camera[1], a.camera[2]);
      go.camera.target = rg::Vec3(a.camera[3], a.camera[4], a.camera[5]);
      go.camera.up = rg::Vec3(a.camera[6], a.camera[7], a.camera[8]);
      go.camera.fovyDeg = a.camera[9];
    } else if (scene.camera) {
      go.camera = *scene.camera;
    } else {
      throw rg::Error("the scene has no camera: give --camera");
    }
    rg::Gatherer::validate(go);
  };
  rg::LoadedSolution loaded;  // --solution: read, not solved
  rg::RadiosityStats loadedStats;
  const rg::RadiositySolution* solution = nullptr;
  if (a.solution.empty()) {
    loadAndSolve(c, progress, s, checkOptions);
    solution = &s.solver->solution();
  } else {
    s.rep.scene = c.scene.empty() ? a.solution : c.scene;
    s.rep.threads = c.ro.threads > 0 ? c.ro.threads : tbb::info::default_concurrency();
    auto t = Clock::now();
    loaded = rg::readSolution(a.solution);
    if (!c.scene.empty()) s.scene = rg::loadScene(c.scene);  // a camera of the scene's wins
    else s.scene.camera = loaded.camera;
    checkOptions(s.scene);
    s.rep.timeLoad = since(t);
    loadedStats = rg::statsOf(*loaded.solution);
    s.rep.mesh = &loaded.mesh->report;
    s.rep.radiosity = &loadedStats;
    s.rep.options = &c.ro;
    solution = loaded.solution.get();
  }
  go.progress = [&](double f) { return progress(f, "gather"); };
  rg::Gatherer g(*solution, go);
  rg::Image img = g.render();
  auto t = Clock::now();
  rg::writeExr(a.out, img);
  std::string png = a.png;
  if (png.empty()) png = std::filesystem::path(a.out).replace_extension(".png").string();
  double ev = std::isfinite(a.exposure) ? a.exposure : rg::autoExposure(img);
  if (png != "none") rg::writePng(png, img, ev);
  if (!a.elements.empty()) rg::writeElementsVtp(a.elements, *solution);
  s.rep.timeWrite = since(t);

  rg::GatherReport gr{&g.options(), &g.stats(), &g.estimator(), a.out, png};
  std::cout << rg::summaryText(s.rep) << rg::gatherSummaryText(gr);
  if (!a.stats.empty()) rg::writeTextFile(a.stats, rg::renderStatsJson(s.rep, gr));
  return 0;
}

// The meshed patches and materials for an independent renderer (the study's ground truth).
int runExport(const std::string& scenePath, const rg::MeshOptions& mo, const std::string& dir) {
  rg::Scene scene = rg::loadScene(scenePath);
  printWarnings(scene);
  rg::PatchMesh mesh = rg::meshScene(scene, mo);
  printMeshWarnings(scene, mesh);
  rg::exportScene(dir, mesh, scene.camera);
  std::printf("exported %zu patches in %zu materials to %s\n", mesh.patches.size(), mesh.materials.size(),
              dir.c_str());
  return 0;
}

void addCommon(CLI::App* c, CommonArgs& a, bool sceneRequired = true) {
  auto* scene = c->add_option("scene", a.scene, "OBJ (Kd = reflectance, Ke = emitted radiance) or MGF scene");
  if (sceneRequired) scene->required();
  CliBinder bind{c};
  rg::visitOptions(a.mo, bind);
  rg::visitOptions(a.ro, bind);
  c->add_flag("--quiet", a.quiet, "no progress bar");
}
} // namespace

int main(int argc, char** argv) {
  CLI::App app{"RadGather: hierarchical radiosity with a Monte Carlo final gather"};
  app.require_subcommand(1);
  CommonArgs common;
  SolveArgs sa;
  RenderArgs ra;
  auto* solve = app.add_subcommand("solve", "Mesh and solve a scene with hierarchical radiosity");
  addCommon(solve, common);
  solve->add_option("--out", sa.out, "elements .vtp (empty: none)")->capture_default_str();
  solve->add_option("--links", sa.links, "links .vtp (lines receiver -> source)");
  solve->add_option("--solution", sa.solution,
                    "the whole solution (.vtm with its hierarchy and links .vtp), for render --solution and VTK");
  solve->add_option("--stats", sa.stats, "stats .json with every figure of the report");

  auto* render = app.add_subcommand("render", "Solve, then final-gather an image per pixel");
  addCommon(render, common, false);
  render->add_option("--out", ra.out, "OpenEXR image (R,G,B, StdError.R/G/B, Samples)")->required();
  render->add_option("--png", ra.png, "sRGB preview (default: --out with .png; 'none' for no preview)");
  render->add_option("--exposure", ra.exposure, "preview exposure in stops (default: automatic)");
  render->add_option("--stats", ra.stats, "stats .json");
  render->add_option("--elements", ra.elements, "also write the elements .vtp");
  render->add_option("--solution", ra.solution,
                     "render this solution (.vtm from solve --solution) instead of solving (camera: --camera, else the scene if given, else the one saved with the solution)");
  render->add_option("--camera", ra.camera, "eye(3) target(3) up(3) fovy (default: the scene's)")->expected(10);
  render->add_option("--size", ra.size, "image width and height")->expected(2)->capture_default_str();
  CliBinder renderBind{render};
  rg::visitOptions(ra.go, renderBind);
  std::string estimatorHelp = "final gather estimator:";
  for (const rg::EstimatorInfo* e : rg::estimatorRegistry())
    estimatorHelp += std::string("\n    ") + e->name + " (" + e->section + "): " + e->help;
  render->get_option("--estimator")->description(estimatorHelp);

  std::string exportScenePath, exportDir;
  rg::MeshOptions exportMesh;
  auto* exp = app.add_subcommand("export", "Write the meshed patches (one PLY per material) and scene.json for another renderer");
  exp->add_option("scene", exportScenePath, "OBJ or MGF scene")->required();
  exp->add_option("--dir", exportDir, "output directory")->required();
  CliBinder exportBind{exp};
  rg::visitOptions(exportMesh, exportBind);

  auto* opts = app.add_subcommand("options", "List the options of solve and render with their defaults, as JSON");

  bool estimatorsJson = false;
  auto* est = app.add_subcommand("estimators", "List the final gather's estimators (the registry)");
  est->add_flag("--json", estimatorsJson, "as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the parser's message and usage
    return rg::exitStatus(rg::ErrorKind::Input);
  }
  if (*opts) {  // the option table (read by the test that keeps VTK and ParaView in step), and
                 // every option each subcommand really has, with CLI11's default
    nlohmann::json j = nlohmann::json::parse(rg::optionsJson());
    for (CLI::App* sub : {solve, render, exp}) {
      j["cli"][sub->get_name()] = nlohmann::json::array();
      for (const CLI::Option* o : sub->get_options()) {
        if (o->get_single_name() == "help") continue;
        j["cli"][sub->get_name()].push_back({{"name", o->get_single_name()}, {"default", o->get_default_str()},
                                             {"positional", o->get_lnames().empty()}});
      }
    }
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  if (*est) {
    nlohmann::json j = nlohmann::json::array();
    for (const rg::EstimatorInfo* e : rg::estimatorRegistry()) {
      j.push_back({{"name", e->name}, {"label", e->label}, {"section", e->section}, {"help", e->help},
                   {"uses_method", e->usesMethod}, {"uses_colour", e->usesColour},
                   {"display", e->makeDisplay != nullptr}});
      if (!estimatorsJson) std::printf("%-12s %-4s %s\n", e->name, e->section, e->help);
    }
    if (estimatorsJson) std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);
  try {
    if (*solve) return runSolve(common, sa);
    if (*render) return runRender(common, ra);
    if (*exp) return runExport(exportScenePath, exportMesh, exportDir);
  } catch (const rg::Error& e) {
    if (e.kind() == rg::ErrorKind::Aborted) {
      const int sig = gSignal.load();
      std::fprintf(stderr, "\nradgather: aborted (%s): %s; no output written\n",
                   sig == SIGTERM ? "SIGTERM" : "SIGINT", e.what());
      return 128 + (sig ? sig : SIGINT);
    }
    std::fprintf(stderr, "\nradgather: %s: %s\n",
                 e.kind() == rg::ErrorKind::Input ? "error"
                 : e.kind() == rg::ErrorKind::IO  ? "I/O error"
                                                  : "internal error (please report)",
                 e.what());
    return rg::exitStatus(e.kind());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "\nradgather: error: out of memory\n");
    return rg::exitStatus(rg::ErrorKind::IO);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nradgather: internal error (please report): %s\n", e.what());
    return rg::exitStatus(rg::ErrorKind::Internal);
  }
  return 0;
}
