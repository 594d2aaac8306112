// radgather-study: what accuracy costs in time, measured in one run on one machine.
//  1. Ray rate: shadow rays per second achieved inside the gather, against a raw Embree
//     rtcOccluded1 loop over the same scene (random point pairs on its patches), 1 and 2 threads.
//  2. Noise at equal rays per pixel: RMSE against a high-spp reference (method B, as in the
//     paper), for the hemisphere (2.1), next-event (2.2) and link importance (2.4, A-D, both
//     colour modes) estimators; the reference's own variance is subtracted.
//  3. Thread scaling of the gather.
// Usage: radgather-study [SCENE] [--size N] [--budget RAYS] [--ref-spp N] [--json FILE] [--images DIR]
//  --images DIR writes the reference and each equal-ray image as EXR + PNG (one exposure for all),
//  the comparison of the paper's Figs. 1-4.
#include "Error.h"
#include "Gather.h"
#include "Image.h"
#include "Meshing.h"
#include "Radiosity.h"
#include "RayScene.h"
#include "Sampling.h"
#include "Scene.h"

#include <embree3/rtcore.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <chrono>
#include <cfloat>
#include <cstdio>
#include <fstream>
#include <string>

using namespace rg;
using Clock = std::chrono::steady_clock;

namespace {
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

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
  RTCScene scene = static_cast<RTCScene>(rs.embreeScene());
  std::atomic<size_t> hits{0};
  tbb::task_arena arena(threads);
  auto t0 = Clock::now();
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, nrays, 4096), [&](const tbb::blocked_range<size_t>& r) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      size_t h = 0;
      for (size_t i = r.begin(); i < r.end(); ++i) {
        RTCRay ray;
        ray.org_x = org[3 * i]; ray.org_y = org[3 * i + 1]; ray.org_z = org[3 * i + 2];
        ray.dir_x = dir[3 * i]; ray.dir_y = dir[3 * i + 1]; ray.dir_z = dir[3 * i + 2];
        ray.tnear = 0; ray.tfar = tfar[i]; ray.mask = ~0u; ray.time = 0; ray.flags = 0;
        rtcOccluded1(scene, &ctx, &ray);
        h += ray.tfar < 0;
      }
      hits += h;
    });
  });
  double t = since(t0);
  return double(nrays) / t;
}

struct Run {
  Image img;
  GatherStats st;
};

Run render(const RadiositySolver& s, const Scene& sc, Estimator e, Method m, ColourMode c, int spp, int size,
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
  Gatherer g(s, o);
  Run r;
  r.img = g.render();
  r.st = g.stats();
  return r;
}

// RMSE of a against the reference, with the reference's own variance removed. That variance
// is measured from two independent reference renders (refVar = mean (r1 - r2)^2 / 4 for their
// average), not from the per-pixel standard errors: with stratified samples those overestimate
// the true error badly at edges (stratified jitter converges faster than 1/N there).
double rmse(const Image& a, const Image& ref, double refVar, double* raw) {
  double mse = 0;
  for (size_t i = 0; i < a.rgb.size(); ++i) {
    double d = double(a.rgb[i]) - ref.rgb[i];
    mse += d * d;
  }
  mse /= a.rgb.size();
  if (raw) *raw = std::sqrt(mse);
  return std::sqrt(std::max(0.0, mse - refVar));
}
} // namespace

int main(int argc, char** argv) {
  std::string scenePath = RG_DATA_DIR "/cornell_box.obj", jsonPath, imageDir;
  int size = 64, budget = 32, refSpp = 1024;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) { std::fprintf(stderr, "%s needs a value\n", a.c_str()); std::exit(2); }
      return argv[++i];
    };
    if (a == "--size") size = std::stoi(next());
    else if (a == "--budget") budget = std::stoi(next());
    else if (a == "--ref-spp") refSpp = std::stoi(next());
    else if (a == "--json") jsonPath = next();
    else if (a == "--images") imageDir = next();
    else if (!a.empty() && a[0] != '-') scenePath = a;
    else { std::fprintf(stderr, "usage: radgather-study [SCENE] [--size N] [--budget RAYS] [--ref-spp N] [--json FILE] [--images DIR]\n"); return 2; }
  }
  try {
    Scene sc = loadObj(scenePath);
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
      double raw = rawOcclusionRate(s, th, 1 << 21) * 1e-6;
      J["raw_mrays_per_s"][std::to_string(th)] = raw;
      for (auto [e, m] : {std::pair{Estimator::LinkImportance, Method::A}, std::pair{Estimator::LinkImportance, Method::B},
                          std::pair{Estimator::LinkImportance, Method::C}, std::pair{Estimator::NextEvent, Method::B}}) {
        // K = gather samples per camera hit (1: one camera ray per shadow ray; 16: the camera
        // ray and look-ups are shared, as in a production final gather).
        for (int K : {1, 16}) {
          Run r = render(s, sc, e, m, ColourMode::Balance, 16 / (K == 1 ? 1 : 4), 128, th, 1, K);
          double rate = double(r.st.shadowRays) / r.st.timeRender * 1e-6;
          std::string name = std::string(estimatorName(e)) + (e == Estimator::LinkImportance ? std::string(" ") + methodName(m) : "");
          std::printf("%-24s %8d %6d %14.2f %14.2f %7.0f%%\n", name.c_str(), th, K, rate, raw, 100 * rate / raw);
          J["ray_rate"][name][std::to_string(th)]["K" + std::to_string(K)] = {
              {"shadow_mrays_per_s", rate}, {"ratio_to_raw", rate / raw}, {"all_mrays_per_s", r.st.mraysPerSec}};
        }
      }
    }

    // 2. Noise at equal rays per pixel.
    std::printf("\n2. RMSE at equal rays per pixel (%d rays incl. camera rays), %dx%d, reference: links B %d spp\n",
                budget, size, size, refSpp);
    auto tr = Clock::now();
    // Two independent halves of the reference: their average is the reference, their
    // difference measures its variance.
    Run ref = render(s, sc, Estimator::LinkImportance, Method::B, ColourMode::Balance, std::max(1, refSpp / 2), size, 0, 12345);
    Run ref2 = render(s, sc, Estimator::LinkImportance, Method::B, ColourMode::Balance, std::max(1, refSpp / 2), size, 0, 54321);
    double refVar = 0;
    for (size_t i = 0; i < ref.img.rgb.size(); ++i) {
      double d = double(ref.img.rgb[i]) - ref2.img.rgb[i];
      refVar += 0.25 * d * d;
      ref.img.rgb[i] = 0.5f * (ref.img.rgb[i] + ref2.img.rgb[i]);
    }
    refVar /= ref.img.rgb.size();
    std::printf("   reference: %.1f s, its own RMS error %.4g (from two independent halves)\n", since(tr),
                std::sqrt(refVar));
    const double ev = autoExposure(ref.img);
    auto save = [&](const Image& img, std::string name) {
      if (imageDir.empty()) return;
      for (auto& ch : name)
        if (ch == ' ') ch = '_';
      writeExr(imageDir + "/" + name + ".exr", img);
      writePng(imageDir + "/" + name + ".png", img, ev);
    };
    save(ref.img, "reference");
    J["reference"] = {{"spp", refSpp}, {"rms_error", std::sqrt(refVar)}, {"size", size}};
    struct Cfg { Estimator e; Method m; ColourMode c; };
    const Cfg cfgs[] = {
        {Estimator::Hemisphere, Method::B, ColourMode::Sum},        {Estimator::NextEvent, Method::B, ColourMode::Sum},
        {Estimator::LinkImportance, Method::A, ColourMode::Balance}, {Estimator::LinkImportance, Method::B, ColourMode::Balance},
        {Estimator::LinkImportance, Method::B, ColourMode::Sum},    {Estimator::LinkImportance, Method::C, ColourMode::Balance},
        {Estimator::LinkImportance, Method::D, ColourMode::Balance},
    };
    std::printf("%-26s %8s %6s %10s %10s %10s %9s\n", "estimator", "rays/smp", "spp", "rays/pix", "RMSE", "RMSE raw", "time s");
    double rmseNee = 0, rmseLinksB = 0;
    for (const Cfg& c : cfgs) {
      // Measure rays per sample on a small pilot, then choose spp for the budget.
      Run pilot = render(s, sc, c.e, c.m, c.c, 4, 32, 0, 7);
      double rps = pilot.st.raysPerSample();
      int spp = std::max(1, int(std::lround(budget / rps)));
      Run r = render(s, sc, c.e, c.m, c.c, spp, size, 0, 99);
      double raw;
      double e = rmse(r.img, ref.img, refVar, &raw);
      std::string name = std::string(estimatorName(c.e));
      if (c.e == Estimator::LinkImportance) name += std::string(" ") + methodName(c.m) + " " + colourName(c.c);
      std::printf("%-26s %8.2f %6d %10.1f %10.4g %10.4g %9.3f\n", name.c_str(), r.st.raysPerSample(), spp,
                  r.st.raysPerSample() * spp, e, raw, r.st.timeRender);
      J["noise"][name] = {{"rays_per_sample", r.st.raysPerSample()}, {"spp", spp}, {"rmse", e}, {"rmse_raw", raw},
                          {"time_s", r.st.timeRender}};
      save(r.img, name);
      if (c.e == Estimator::NextEvent) rmseNee = e;
      if (c.e == Estimator::LinkImportance && c.m == Method::B && c.c == ColourMode::Balance) rmseLinksB = e;
    }
    if (rmseNee > 0) {
      std::printf("   RMSE ratio links B / nee at equal rays: %.3f\n", rmseLinksB / rmseNee);
      J["rmse_ratio_linksB_over_nee"] = rmseLinksB / rmseNee;
    }

    // 3. Threads.
    std::printf("\n3. Thread scaling (links B, 128x128, 16 spp)\n");
    double t1 = 0;
    for (int th : {1, 2}) {
      Run r = render(s, sc, Estimator::LinkImportance, Method::B, ColourMode::Balance, 16, 128, th, 1);
      if (th == 1) t1 = r.st.timeRender;
      std::printf("   %d thread(s): %.3f s, speed-up %.2f\n", th, r.st.timeRender, t1 / r.st.timeRender);
      J["threads"][std::to_string(th)] = {{"time_s", r.st.timeRender}, {"speedup", t1 / r.st.timeRender}};
    }
    if (!jsonPath.empty()) std::ofstream(jsonPath) << J.dump(2) << "\n";
  } catch (const Error& e) {
    std::fprintf(stderr, "radgather-study: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
