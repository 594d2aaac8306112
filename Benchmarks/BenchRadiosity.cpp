// Benchmarks of the radiosity phase (Google Benchmark). Run:
//   build/bin/RadGatherBenchmarks --benchmark_counters_tabular=true
// Ratios are what matter: every benchmark here runs in the same process on the same machine.
#include "geometry/FormFactor.h"
#include "scene/Meshing.h"
#include "radiosity/Radiosity.h"
#include "geometry/RayScene.h"
#include "scene/Scene.h"

#include <benchmark/benchmark.h>
#include <random>

using namespace rg;

namespace {
const Scene& cornell() {
  static Scene s = loadObj(RG_DATA_DIR "/cornell_box.obj");
  return s;
}
PatchMesh paperMesh() {
  MeshOptions mo;
  mo.maxEdge = 95.0;  // 366 patches, the paper's scale (361), with the faces uncut as the paper's
  mo.contactGap = 0;
  return meshScene(cornell(), mo);
}
} // namespace

// The paper's scale: ~361 patches refined to ~6.4k elements.
static void BM_SolvePaperScale(benchmark::State& st) {
  PatchMesh mesh = paperMesh();
  RadiosityOptions o;
  o.eps = 2e-5;
  o.threads = static_cast<int>(st.range(0));
  RadiosityStats last;
  for (auto _ : st) {
    RadiositySolver s(mesh, o);
    s.solve();
    last = s.stats();
  }
  st.counters["patches"] = last.patches;
  st.counters["elements"] = last.elements;
  st.counters["links"] = last.links;
  st.counters["shadow_rays"] = double(last.shadowRays);
  st.counters["link_MiB"] = last.linkStoreBytes / 1048576.0;
  st.counters["t_links_s"] = last.timeInitialLinks;
  st.counters["t_refine_s"] = last.timeRefine;
  st.counters["t_solve_s"] = last.timeSolve;
}
BENCHMARK(BM_SolvePaperScale)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

// Raw Embree occlusion queries between random point pairs on the paper-scale patches: the
// ceiling for the solver's visibility rays (same scene, same ray distribution kind).
static void BM_RawOcclusion(benchmark::State& st) {
  PatchMesh mesh = paperMesh();
  std::vector<Polygon> polys;
  for (const auto& p : mesh.patches) polys.push_back(p.poly);
  RayScene rs(polys);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<Vec3, Vec3>> pairs;
  for (int i = 0; i < 1 << 16; ++i) {
    const Patch& a = mesh.patches[rng() % mesh.patches.size()];
    const Patch& b = mesh.patches[rng() % mesh.patches.size()];
    pairs.push_back({a.poly.sampleUniform(u(rng), u(rng)) + rs.offset() * a.normal,
                     b.poly.sampleUniform(u(rng), u(rng)) + rs.offset() * b.normal});
  }
  size_t i = 0, n = 0;
  for (auto _ : st) {
    const auto& [x, y] = pairs[i++ & (pairs.size() - 1)];
    Vec3 d = y - x;
    double len = glm::length(d);
    benchmark::DoNotOptimize(rs.occluded(x, d / len, len - rs.offset()));
    ++n;
  }
  st.counters["rays_per_s"] = benchmark::Counter(double(n), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RawOcclusion);

// Form factor of one link: Gauss order q on the receiver, Lambert's formula per point.
static void BM_FormFactor(benchmark::State& st) {
  PatchMesh mesh = paperMesh();
  const int q = static_cast<int>(st.range(0));
  size_t i = 0;
  for (auto _ : st) {
    const auto& a = mesh.patches[i % mesh.patches.size()];
    const auto& b = mesh.patches[(i * 7 + 3) % mesh.patches.size()];
    benchmark::DoNotOptimize(formFactorPolygonPolygon(a.poly, b.poly, q));
    ++i;
  }
}
BENCHMARK(BM_FormFactor)->Arg(1)->Arg(2)->Arg(3)->Arg(4);

// The contour's angle per edge: edgeAngle against std::atan2 on the same pairs (|cross|, dot)
// of random vectors (the ratio of the two is what counts, in one run).
namespace {
const std::vector<std::pair<double, double>>& anglePairs() {
  static const std::vector<std::pair<double, double>> v = [] {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> g;
    std::vector<std::pair<double, double>> out;
    for (int i = 0; i < 1 << 12; ++i) {
      const Vec3 p(g(rng), g(rng), g(rng)), q(g(rng), g(rng), g(rng));
      out.push_back({glm::length(glm::cross(p, q)), glm::dot(p, q)});
    }
    return out;
  }();
  return v;
}
template <class F> void angleLoop(benchmark::State& st, F&& f) {
  const auto& v = anglePairs();
  for (auto _ : st) {
    double sum = 0;
    for (const auto& [s, c] : v) sum += f(s, c);
    benchmark::DoNotOptimize(sum);
  }
  st.counters["angles_per_s"] = benchmark::Counter(double(st.iterations() * v.size()), benchmark::Counter::kIsRate);
}
}  // namespace
static void BM_EdgeAngle(benchmark::State& st) { angleLoop(st, [](double s, double c) { return edgeAngle(s, c); }); }
BENCHMARK(BM_EdgeAngle);
static void BM_StdAtan2(benchmark::State& st) { angleLoop(st, [](double s, double c) { return std::atan2(s, c); }); }
BENCHMARK(BM_StdAtan2);

BENCHMARK_MAIN();
