// radgather-study: the cost of the gather's machinery, measured in one run on one machine (the
// accuracy-cost study, scripts/study.sh, calls it and puts its numbers in its report; accuracy
// itself is measured there, against Mitsuba 3, never against our own estimators).
//  1. Ray rate: shadow rays per second achieved inside the gather, against a raw Embree
//     rtcOccluded1 loop over the same scene (random point pairs on its patches), 1 and 2 threads;
//     and the default estimator's rate of all its rays against the raw rates of both kinds of
//     query (occlusion, closest hit).
//  2. Cost per call, on one thread, of each unit a gather sample is made of: choosing a link
//     from an alias table, the samplers of methods A, B (spherical triangle and rectangle) and
//     C, Lambert's formula (method D), and one raw rtcOccluded1.
//  3. Thread scaling of the gather: links B, and the default estimator end to end at 128^2,
//     256^2 and 512^2.
// Usage: radgather-study [SCENE] [--quick] [--json FILE]
#include "Error.h"
#include "gather/Gather.h"
#include "io/Image.h"
#include "scene/Meshing.h"
#include "radiosity/Radiosity.h"
#include "geometry/RayScene.h"
#include "sampling/Sampling.h"
#include "scene/Scene.h"

#include <embree3/rtcore.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <chrono>
#include <cfloat>
#include <cstdio>
#include <fstream>
#include <string>

using namespace rg;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// Rays per second of query(scene, ctx, i) over i in [0, nrays), on `threads` threads; the
// queries' results (hit or blocked) are summed so that none is optimised away.
template <class Query>
double raysPerSecond(const RayScene& rs, int threads, size_t nrays, Query&& query) {
  RTCScene scene = static_cast<RTCScene>(rs.embreeScene());
  std::atomic<size_t> hits{0};
  tbb::task_arena arena(threads);
  auto t0 = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nrays, 4096), [&](const tbb::blocked_range<size_t>& r) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      size_t h = 0;
      for (size_t i = r.begin(); i < r.end(); ++i) h += query(scene, ctx, i) ? 1 : 0;
      hits += h;
    });
  });
  return double(nrays) / since(t0);
}

// Raw Embree: rtcOccluded1 between random point pairs on two different patches that face each
// other (the kind of ray the gather casts: x in front of y's patch and y in front of x's), with
// the ends offset off the surfaces the way the gather does; no other work. Rays per second.
double rawOcclusionRate(const RadiositySolver& s, int threads, size_t nrays) {
  const auto& el = s.elements();
  const RayScene& rs = s.rayScene();
  const int P = s.stats().patches;
  Rng rng(1, 1);
  std::vector<float> org(3 * nrays), dir(3 * nrays), tfar(nrays);
  for (size_t i = 0; i < nrays; ++i) {
    Vec3 x, y, d;
    for (;;) {
      const Element& a = el[rng.next() % P];
      const Element& b = el[rng.next() % P];
      if (&a == &b) continue;
      const double u1 = rng.uniform(), u2 = rng.uniform(), u3 = rng.uniform(), u4 = rng.uniform();
      x = a.poly.sampleUniform(u1, u2) + rs.offset() * a.normal - rs.centre();
      y = b.poly.sampleUniform(u3, u4) + rs.offset() * b.normal - rs.centre();
      d = y - x;
      if (glm::dot(d, a.normal) > 0 && glm::dot(d, b.normal) < 0) break;
    }
    double len = glm::length(d);
    d /= len;
    for (int c = 0; c < 3; ++c) { org[3 * i + c] = float(x[c]); dir[3 * i + c] = float(d[c]); }
    tfar[i] = float(std::max(0.0, len - rs.offset()));
  }
  return raysPerSecond(rs, threads, nrays, [&](RTCScene scene, RTCIntersectContext& ctx, size_t i) {
    RTCRay ray;
    ray.org_x = org[3 * i]; ray.org_y = org[3 * i + 1]; ray.org_z = org[3 * i + 2];
    ray.dir_x = dir[3 * i]; ray.dir_y = dir[3 * i + 1]; ray.dir_z = dir[3 * i + 2];
    ray.tnear = 0; ray.tfar = tfar[i]; ray.mask = ~0u; ray.time = 0; ray.flags = 0;
    rtcOccluded1(scene, &ctx, &ray);
    return ray.tfar < 0;
  });
}

// Raw Embree closest-hit queries (rtcIntersect1) from random points on the patches in cosine
// directions: the kind of ray the camera and nee's hemisphere sample cast. Rays per second.
double rawIntersectRate(const RadiositySolver& s, int threads, size_t nrays) {
  const auto& el = s.elements();
  const RayScene& rs = s.rayScene();
  const int P = s.stats().patches;
  Rng rng(2, 2);
  std::vector<float> org(3 * nrays), dir(3 * nrays);
  for (size_t i = 0; i < nrays; ++i) {
    const Element& a = el[rng.next() % P];
    const double u1 = rng.uniform(), u2 = rng.uniform();
    const Vec3 x = a.poly.sampleUniform(u1, u2) + rs.offset() * a.normal - rs.centre();
    Vec3 t, b;
    makeFrame(a.normal, t, b);
    const Vec3 l = sampleCosineHemisphere(rng.uniform(), rng.uniform());
    const Vec3 d = glm::normalize(l.x * t + l.y * b + l.z * a.normal);
    for (int c = 0; c < 3; ++c) { org[3 * i + c] = float(x[c]); dir[3 * i + c] = float(d[c]); }
  }
  return raysPerSecond(rs, threads, nrays, [&](RTCScene scene, RTCIntersectContext& ctx, size_t i) {
    RTCRayHit rh;
    rh.ray.org_x = org[3 * i]; rh.ray.org_y = org[3 * i + 1]; rh.ray.org_z = org[3 * i + 2];
    rh.ray.dir_x = dir[3 * i]; rh.ray.dir_y = dir[3 * i + 1]; rh.ray.dir_z = dir[3 * i + 2];
    rh.ray.tnear = 0; rh.ray.tfar = FLT_MAX; rh.ray.mask = ~0u; rh.ray.time = 0; rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene, &ctx, &rh);
    return rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
  });
}

struct Run {
  Image img;
  GatherStats st;
  double wall = 0;  // the Gatherer's construction (tables, guides: serial set-up) and its render
};

Run render(const RadiositySolver& s, const Scene& sc, const std::string& e, Method m, ColourMode c, int spp, int size,
           int threads, uint64_t seed, int hitSamples = 1) {
  GatherOptions o;
  o.hitSamples = hitSamples;
  o.estimator = e;
  o.method = m;
  o.colour = c;
  o.spp = spp;
  o.width = o.height = size;
  o.threads = threads;
  o.seed = seed;
  o.camera = *sc.camera;
  const auto t0 = Clock::now();
  Gatherer g(s, o);
  Run r;
  r.img = g.render();
  r.wall = since(t0);
  r.st = g.stats();
  return r;
}

// Nanoseconds per call, on one thread, of each unit of a gather sample, over `calls` calls with
// inputs drawn beforehand (points in front of random patches of the scene, as the gather sees
// them). The results are summed into a sink so that nothing is optimised away.
nlohmann::json perCallCosts(const RadiositySolver& s, size_t calls) {
  const auto& el = s.elements();
  const int P = s.stats().patches;
  Rng rng(3, 3);
  struct Pair { Vec3 x, n; int j; };
  std::vector<Pair> pairs;
  while (pairs.size() < 4096) {
    const Element& a = el[rng.next() % P];
    const int j = int(rng.next() % P);
    const Element& b = el[j];
    if (&a == &b) continue;
    Vec3 x = a.poly.sampleUniform(rng.uniform(), rng.uniform());
    if (glm::dot(b.poly.centroid() - x, a.normal) <= 0 || glm::dot(x - b.poly.centroid(), b.normal) <= 0) continue;
    pairs.push_back({x, a.normal, j});
  }
  std::vector<double> w(256);
  for (double& v : w) v = rng.uniform() * rng.uniform();
  AliasTable table(w);
  const RayScene& rs = s.rayScene();
  RTCScene scene = static_cast<RTCScene>(rs.embreeScene());
  double sink = 0;
  nlohmann::json J;
  auto time = [&](const char* name, auto&& f) {
    auto t0 = Clock::now();
    for (size_t i = 0; i < calls; ++i) sink += f(pairs[i & 4095], (double(i & 1023) + 0.5) / 1024.0,
                                                 double((i * 2654435761u) & 1023) / 1024.0);
    J[name] = since(t0) / double(calls) * 1e9;
  };
  time("choose a link (alias table, 256 entries)", [&](const Pair&, double u, double) {
    return double(table.sample(u));
  });
  time("A: uniform area point", [&](const Pair& p, double u, double v) {
    return el[p.j].poly.sampleUniform(u, v).x;
  });
  time("B: solid-angle sampler, build + sample", [&](const Pair& p, double u, double v) {
    SolidAngleSampler b(p.x, el[p.j].poly);
    return b.sample(u, v).x + b.solidAngle();
  });
  time("B: spherical triangle, build + sample", [&](const Pair& p, double u, double v) {
    const Polygon& q = el[p.j].poly;
    SphericalTriangle t(p.x, q.v[0], q.v[1], q.v[2]);
    return t.sample(u, v).x;
  });
  time("C: cosine (theta,phi) box, build + sample + hit test", [&](const Pair& p, double u, double v) {
    CosineBoxSampler c(p.x, p.n, el[p.j].poly);
    Vec3 d = c.sample(u, v);
    return d.x + (c.hitsPolygon(d) ? 1.0 : 0.0);
  });
  time("D: Lambert's formula (projected solid angle)", [&](const Pair& p, double, double) {
    return projectedSolidAngle(p.x, p.n, el[p.j].poly);
  });
  time("one raw rtcOccluded1 (x to the source's centroid)", [&](const Pair& p, double, double) {
    Vec3 o = p.x + rs.offset() * p.n - rs.centre();
    Vec3 d = el[p.j].poly.centroid() - rs.centre() - o;
    const double len = glm::length(d);
    d /= len;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    RTCRay ray;
    ray.org_x = float(o.x); ray.org_y = float(o.y); ray.org_z = float(o.z);
    ray.dir_x = float(d.x); ray.dir_y = float(d.y); ray.dir_z = float(d.z);
    ray.tnear = 0; ray.tfar = float(std::max(0.0, len - rs.offset())); ray.mask = ~0u; ray.time = 0; ray.flags = 0;
    rtcOccluded1(scene, &ctx, &ray);
    return double(ray.tfar < 0);
  });
  J["_sink"] = sink;  // keeps the loops alive
  J.erase("_sink");
  return J;
}
} // namespace

int main(int argc, char** argv) {
  std::string scenePath = RG_DATA_DIR "/cornell_box.obj", jsonPath;
  bool quick = false;
  CLI::App app{"radgather-study: the cost of the final gather's machinery, in one run"};
  app.add_option("scene", scenePath, "scene (default: the Cornell box)")->capture_default_str();
  app.add_flag("--quick", quick, "fewer rays and samples (the study's CI smoke run)");
  app.add_option("--json", jsonPath, "write every figure to this JSON file");
  CLI11_PARSE(app, argc, argv);
  try {
    Scene sc = loadScene(scenePath);
    if (!sc.camera) throw Error("the scene has no camera");
    PatchMesh mesh = meshScene(sc);
    RadiosityOptions ro;
    RadiositySolver s(mesh, ro);
    auto t0 = Clock::now();
    s.solve();
    std::printf("scene %s: %d patches, %d elements, %d links, solved in %.2f s\n", scenePath.c_str(),
                s.stats().patches, s.stats().elements, s.stats().links, since(t0));
    nlohmann::json J;
    J["scene"] = scenePath;
    J["elements"] = s.stats().elements;
    J["links"] = s.stats().links;

    // 1. Ray rate.
    std::printf("\n1. Shadow-ray rate in the gather vs raw Embree rtcOccluded1 (same scene)\n");
    std::printf("%-24s %8s %6s %14s %14s %8s\n", "estimator", "threads", "K", "shadow Mray/s", "raw Mray/s", "ratio");
    for (int th : {1, 2}) {
      double raw = rawOcclusionRate(s, th, quick ? (1 << 17) : (1 << 21)) * 1e-6;
      J["raw_mrays_per_s"][std::to_string(th)] = raw;
      for (auto [e, m] : {std::pair<std::string, Method>{"links", Method::A}, std::pair<std::string, Method>{"links", Method::B},
                          std::pair<std::string, Method>{"links", Method::C}, std::pair<std::string, Method>{"nee", Method::B}}) {
        // K = gather samples per camera hit (1: one camera ray per shadow ray; 16: the camera
        // ray and look-ups are shared, as in a production final gather).
        for (int K : {1, 16}) {
          Run r = render(s, sc, e, m, ColourMode::Balance, (quick ? 4 : 16) / (K == 1 ? 1 : 4), quick ? 64 : 128, th, 1, K);
          double rate = double(r.st.shadowRays) / r.st.timeRender * 1e-6;
          std::string name = e + (e == "links" ? std::string(" ") + methodName(m) : "");
          std::printf("%-24s %8d %6d %14.2f %14.2f %7.0f%%\n", name.c_str(), th, K, rate, raw, 100 * rate / raw);
          J["ray_rate"][name][std::to_string(th)]["K" + std::to_string(K)] = {
              {"shadow_mrays_per_s", rate}, {"ratio_to_raw", rate / raw}, {"all_mrays_per_s", r.st.mraysPerSec}};
        }
      }
    }

    // 1b. The default estimator as a user runs it (registry default, default options, K = 1),
    // every ray it casts (camera, shadow, hemisphere, guide) against the raw rates of the two
    // kinds of query: occlusion (shadow rays) and closest hit (camera and hemisphere rays,
    // dearer). Its equivalent raw rate weighs each kind by its share of the rays.
    const GatherOptions defaults;
    const int defSize = quick ? 64 : 256, defSpp = quick ? 4 : 32;
    std::printf("\n1b. The default estimator (%s, defaults), %dx%d, %d spp: all its rays vs raw Embree\n",
                defaults.estimator.c_str(), defSize, defSize, defSpp);
    std::printf("%8s %14s %14s %14s %8s\n", "threads", "all Mray/s", "raw occl.", "raw hit", "ratio");
    for (int th : {1, 2}) {
      const double rawO = J["raw_mrays_per_s"][std::to_string(th)].get<double>();
      const double rawH = rawIntersectRate(s, th, quick ? (1 << 16) : (1 << 20)) * 1e-6;
      Run r = render(s, sc, defaults.estimator, defaults.method, defaults.colour, defSpp, defSize, th, 1);
      const double shadow = double(r.st.shadowRays), hit = double(r.st.cameraRays + r.st.hemisphereRays + r.st.guideRays);
      const double rate = (shadow + hit) / r.st.timeRender * 1e-6;
      // The time raw Embree would take for the same rays, as a rate.
      const double raw = (shadow + hit) / (shadow / rawO + hit / rawH);
      std::printf("%8d %14.2f %14.2f %14.2f %7.0f%%\n", th, rate, rawO, rawH, 100 * rate / raw);
      J["default_estimator"]["ray_rate"][std::to_string(th)] = {
          {"all_mrays_per_s", rate}, {"raw_occluded_mrays_per_s", rawO}, {"raw_intersect_mrays_per_s", rawH},
          {"raw_equivalent_mrays_per_s", raw}, {"ratio_to_raw", rate / raw}, {"shadow_share", shadow / (shadow + hit)}};
    }

    // 2. Cost per call of the units of a gather sample.
    std::printf("\n2. Cost per call, 1 thread (ns)\n");
    const size_t calls = quick ? (1 << 16) : (1 << 20);
    J["per_sample_ns"] = perCallCosts(s, calls);
    for (auto& [k, v] : J["per_sample_ns"].items()) std::printf("   %-52s %8.1f\n", k.c_str(), v.get<double>());

    // 3. Threads: links B as before, and the default estimator at three image sizes, end to end
    // (the Gatherer's set-up and its render). Each size alternates 1 and 2 threads `reps` times;
    // the speed-up is the median of the pairs' ratios (the machine's speed drifts between runs).
    std::printf("\n3. Thread scaling (links B, 128x128, %d spp)\n", quick ? 4 : 16);
    double t1 = 0;
    for (int th : {1, 2}) {
      Run r = render(s, sc, "links", Method::B, ColourMode::Balance, quick ? 4 : 16, 128, th, 1);
      if (th == 1) t1 = r.st.timeRender;
      std::printf("   %d thread(s): %.3f s, speed-up %.2f\n", th, r.st.timeRender, t1 / r.st.timeRender);
      J["threads"][std::to_string(th)] = {{"time_s", r.st.timeRender}, {"speedup", t1 / r.st.timeRender}};
    }
    const int reps = quick ? 1 : 3;
    std::printf("\n3b. Thread scaling of the default estimator (%s), end to end, median of %d pairs\n",
                defaults.estimator.c_str(), reps);
    std::printf("%10s %6s %12s %12s %9s\n", "size", "spp", "1 thread s", "2 threads s", "speed-up");
    for (int size : {128, 256, 512}) {
      if (quick && size > 128) break;
      // About the same work per pixel block: 16 spp at 128^2 and 256^2, 8 at 512^2.
      const int spp = quick ? 2 : (size >= 512 ? 8 : 16);
      std::vector<double> ratio, w1, w2;
      for (int k = 0; k < reps; ++k) {
        const double a = render(s, sc, defaults.estimator, defaults.method, defaults.colour, spp, size, 1, 1).wall;
        const double b = render(s, sc, defaults.estimator, defaults.method, defaults.colour, spp, size, 2, 1).wall;
        w1.push_back(a);
        w2.push_back(b);
        ratio.push_back(a / b);
      }
      auto median = [](std::vector<double> v) {
        std::sort(v.begin(), v.end());
        return v[v.size() / 2];
      };
      std::printf("%6dx%-4d %6d %12.3f %12.3f %9.2f\n", size, size, spp, median(w1), median(w2), median(ratio));
      J["default_estimator"]["threads"][std::to_string(size)] = {
          {"spp", spp}, {"time_1_s", median(w1)}, {"time_2_s", median(w2)}, {"speedup", median(ratio)}};
    }
    if (!jsonPath.empty()) std::ofstream(jsonPath) << J.dump(2) << "\n";
  } catch (const Error& e) {
    std::fprintf(stderr, "radgather-study: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
