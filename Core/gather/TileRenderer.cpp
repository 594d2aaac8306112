#include "gather/TileRenderer.h"
#include "Error.h"
#include "gather/Gather.h"
#include "radiosity/Radiosity.h"
#include "geometry/RayScene.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>
#include <algorithm>
#include <sstream>
#include <chrono>
#include <cmath>
#include <numeric>
#include <thread>

namespace rg {
namespace {
// n stratified 2D points in [0,1)^2: a jittered grid when n has a fitting factorisation, else
// Latin hypercube.
void stratified2D(int n, Rng& rng, std::vector<double>& out) {
  out.resize(2 * size_t(n));
  // A jittered a x b grid, a the largest divisor of n up to sqrt(n), when the cells are at most
  // 16 times as long as they are wide (n = 128: 8 x 16; a prime n has none). Latin hypercube
  // samples (below) stratify each coordinate alone: at 128 and 512 spp nee's pixel noise on the
  // Cornell box was 1.2x and 1.6x the square grids' of 64 and 256 spp scaled by 1/sqrt(2), and
  // 512 spp was noisier than 256.
  int a = static_cast<int>(std::floor(std::sqrt(double(n))));
  while (a > 1 && n % a != 0) --a;
  const int b = n / a;
  if ((a > 1 || n == 1) && b <= 16 * a) {
    for (int i = 0; i < n; ++i) {
      out[2 * i] = (i % a + rng.uniform()) / a;
      out[2 * i + 1] = (i / a + rng.uniform()) / b;
    }
    return;
  }
  std::vector<int> perm(n);
  std::iota(perm.begin(), perm.end(), 0);
  for (int i = n - 1; i > 0; --i) std::swap(perm[i], perm[rng.next() % uint32_t(i + 1)]);
  for (int i = 0; i < n; ++i) {
    out[2 * i] = (i + rng.uniform()) / n;
    out[2 * i + 1] = (perm[i] + rng.uniform()) / n;
  }
}
void shuffle(std::vector<int>& v, Rng& rng) {
  for (int i = static_cast<int>(v.size()) - 1; i > 0; --i) std::swap(v[i], v[rng.next() % uint32_t(i + 1)]);
}

// Running mean and variance of one pixel's samples, per channel (Welford).
struct PixelStats {
  RGB mean{0.0}, m2{0.0};
  int n = 0;
  void add(const RGB& v) {
    ++n;
    RGB delta = v - mean;
    mean += delta * (1.0 / n);
    m2 += delta * (v - mean);
  }
};
// A camera inside an object (or behind a wall) sees only the backs of one-sided surfaces, which
// are black: the render would be a black image without a word. A 32x32 grid of probe rays finds
// it first; when at least 90% of those that hit anything hit a back side, it is an input error.
void checkCameraPlacement(const PinholeCamera& cam, const RayScene& rs, const std::vector<Element>& el) {
  constexpr int kProbe = 32;
  int hits = 0, backs = 0;
  for (int j = 0; j < kProbe; ++j)
    for (int i = 0; i < kProbe; ++i) {
      const Vec3 d = cam.direction((i + 0.5) * cam.width / kProbe, (j + 0.5) * cam.height / kProbe);
      const auto h = rs.intersect(cam.eye, d);
      if (h.prim < 0) continue;
      ++hits;
      if (glm::dot(d, el[h.prim].normal) >= 0) ++backs;
    }
  if (hits > 0 && backs >= 0.9 * hits) {
    std::ostringstream m;
    m << "the camera at (" << cam.eye.x << ", " << cam.eye.y << ", " << cam.eye.z << ") sees the back side of the "
      << "surfaces in " << backs << " of the " << hits << " probe directions that hit the scene: it is inside an "
      << "object or behind a wall (surfaces are one-sided and their back sides render black)";
    throw Error(m.str());
  }
}

} // namespace

Image renderTiles(const Gatherer& g, GatherStats& st) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  const GatherOptions& opt = g.options();
  const GatherKernel& kernel = g.kernel();
  PinholeCamera cam(opt.camera, opt.width, opt.height);
  Image img(opt.width, opt.height);
  const int W = opt.width, H = opt.height, T = opt.tile, N = opt.spp, K = opt.hitSamples;
  const int M = g.directionPairs();  // direction pairs per gather sample
  const int tilesX = (W + T - 1) / T, tilesY = (H + T - 1) / T;
  std::atomic<uint64_t> nCam{0}, nShadow{0}, nHemi{0}, nGuide{0};
  const RayScene& rs = kernel.rayScene();
  const auto& el = kernel.elements();
  checkCameraPlacement(cam, rs, el);
  // The gather point that the camera ray in direction d sees: false for a miss or a back side.
  auto cameraPoint = [&](const Vec3& d, GatherPoint& p) {
    const auto h = rs.intersect(cam.eye, d);
    if (h.prim < 0 || glm::dot(d, el[h.prim].normal) >= 0) return false;
    const Element& pe = el[h.prim];
    p.x = h.p - glm::dot(h.p - pe.poly.v[0], pe.normal) * pe.normal;  // onto the plane
    p.leaf = kernel.locateLeaf(h.prim, p.x);
    p.n = el[p.leaf].normal;
    return true;
  };

  tbb::task_arena arena(opt.threads > 0 ? opt.threads : tbb::task_arena::automatic);
  if (g.wantsCoverage()) {
    // The expected gather samples per leaf: one camera ray through each pixel's centre, its
    // leaf counted with the pixel's N * K samples (integer counts: the same for any thread count).
    std::vector<std::atomic<uint32_t>> hits(el.size());
    arena.execute([&] {
      tbb::parallel_for(0, H, [&](int py) {
        for (int px = 0; px < W; ++px) {
          GatherPoint p;
          if (cameraPoint(cam.direction(px + 0.5, py + 0.5), p))
            hits[size_t(p.leaf)].fetch_add(1, std::memory_order_relaxed);
        }
      });
    });
    std::vector<float> expected(el.size());
    for (size_t i = 0; i < el.size(); ++i) expected[i] = float(hits[i].load()) * float(N) * float(K) * float(M);
    g.plan(expected);
    nGuide += uint64_t(W) * uint64_t(H);
  }

  auto renderTile = [&](int tile) {
    const int tx = tile % tilesX, ty = tile / tilesX;
    RayCounts rays;
    HitCache cache;
    std::vector<double> pix, dirs, lights, pairs(2 * size_t(M));
    std::vector<int> order(N), dirOrder(size_t(N) * K * M), lightOrder(N * K);
    for (int py = ty * T; py < std::min(H, (ty + 1) * T); ++py)
      for (int px = tx * T; px < std::min(W, (tx + 1) * T); ++px) {
        const uint64_t pixel = uint64_t(py) * uint64_t(W) + uint64_t(px);
        Rng rng(hashCombine(opt.seed, pixel), 0x5bd1e995u);
        stratified2D(N, rng, pix);
        stratified2D(N * K * M, rng, dirs);
        std::iota(order.begin(), order.end(), 0);
        shuffle(order, rng);  // decorrelate the pixel strata from the gather strata
        // A sample's discrete stratum (c.stratum: which link, which emitter) and its direction
        // pair (c.u) must be independent: taken from the same index, a link that owns strata
        // 0..7 of 16 would only ever see the first half of the pair's square, and its estimate
        // is biased wherever visibility or radiance varies over its source (method B was 0.4%
        // dark in the occluded room). So the pairs go through a permutation of their own.
        std::iota(dirOrder.begin(), dirOrder.end(), 0);
        shuffle(dirOrder, rng);
        // The emitter samples (nee, mis) take a stratified pair too, with a third permutation,
        // independent of the direction's and of the discrete stratum.
        stratified2D(N * K, rng, lights);
        std::iota(lightOrder.begin(), lightOrder.end(), 0);
        shuffle(lightOrder, rng);
        // Gather sample s of the pixel: its direction pair, its light pair and its stratum.
        // With M pairs a sample, sample s takes strata s*M .. s*M+M-1 of the permuted set.
        auto take = [&](SampleContext& c, int s) {
          c.u[0] = dirs[2 * dirOrder[size_t(s) * M]];
          c.u[1] = dirs[2 * dirOrder[size_t(s) * M] + 1];
          if (M > 1) {
            for (int m = 0; m < M; ++m) {
              pairs[2 * m] = dirs[2 * dirOrder[size_t(s) * M + m]];
              pairs[2 * m + 1] = dirs[2 * dirOrder[size_t(s) * M + m] + 1];
            }
            c.uh = pairs.data();
            c.pairs = M;
          }
          c.ul[0] = lights[2 * lightOrder[s]];
          c.ul[1] = lights[2 * lightOrder[s] + 1];
          c.light = true;
          c.stratum = s;
        };
        PixelStats ps;
        for (int i = 0; i < N; ++i) {
          Vec3 d = cam.direction(px + pix[2 * i], py + pix[2 * i + 1]);
          ++rays.camera;
          RGB v(0.0);
          GatherPoint p;
          if (cameraPoint(d, p)) {
            SampleContext c(rng, rays);
            if (K == 1 || g.isDisplay()) {
              take(c, order[i]);
              c.strata = N;
              v = g.radiance(p, c);
            } else {
              // K gather samples at this hit, on strata order[i]*K .. order[i]*K+K-1, sharing
              // the samplers built for x's links; their shadow rays go to Embree 16 at a time,
              // as packets from x.
              cache.reset();
              ShadowBatch batch;
              c.cache = &cache;
              c.batch = &batch;
              c.strata = N * K;
              RGB I(0.0);
              for (int k = 0; k < K; ++k) {
                take(c, order[i] * K + k);
                I += g.irradiance(p, c);
              }
              kernel.flushShadows(batch);
              I += batch.accum;
              const Element& leaf = el[p.leaf];
              v = leaf.Le + leaf.rho * I * (1.0 / (kPi * K));
            }
          }
          ps.add(v);
        }
        const size_t o = size_t(pixel);
        for (int ch = 0; ch < 3; ++ch) {
          img.rgb[3 * o + ch] = static_cast<float>(ps.mean[ch]);
          img.stdErr[3 * o + ch] =
              N > 1 ? static_cast<float>(std::sqrt(std::max(0.0, ps.m2[ch]) / (N - 1) / N)) : 0.f;
        }
        img.samples[o] = static_cast<float>(N * K);
      }
    nCam += rays.camera;
    nShadow += rays.shadow;
    nHemi += rays.hemisphere;
    nGuide += rays.guide;
  };

  const int total = tilesX * tilesY;
  // All tiles in one parallel loop, one tile a task, so that no thread waits at a row's end for
  // the other's last tile (with rows of tiles and a barrier between them, 1 -> 2 threads gained
  // 1.6-1.9x on the Cornell box at 256^2). Progress is reported by the calling thread (a VTK
  // filter's observers expect it there) after each tile it renders; an abort skips the tiles
  // not yet started.
  const std::thread::id caller = std::this_thread::get_id();
  std::atomic<int> done{0};
  std::atomic<bool> aborted{false};
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, total, 1), [&](const tbb::blocked_range<int>& r) {
      for (int t = r.begin(); t < r.end(); ++t) {
        if (aborted.load(std::memory_order_relaxed)) return;
        renderTile(t);
        const int d = done.fetch_add(1) + 1;
        if (opt.progress && std::this_thread::get_id() == caller && !opt.progress(double(d) / total))
          aborted.store(true);
      }
    }, tbb::simple_partitioner());
  });
  if (aborted.load()) throw Error("gather: aborted", ErrorKind::Aborted);
  if (opt.progress && !opt.progress(1.0)) throw Error("gather: aborted", ErrorKind::Aborted);

  st.timeRender = std::chrono::duration<double>(Clock::now() - t0).count();
  st.cameraRays = nCam;
  st.shadowRays = nShadow;
  st.hemisphereRays = nHemi;
  st.guideRays = nGuide;
  st.samples = uint64_t(W) * uint64_t(H) * uint64_t(N) * uint64_t(K);
  st.tablesBuilt = kernel.tablesBuilt();
  st.tableBytes = kernel.tableBytes();
  const double allRays = double(st.cameraRays + st.shadowRays + st.hemisphereRays + st.guideRays);
  st.mraysPerSec = st.timeRender > 0 ? allRays / st.timeRender * 1e-6 : 0;
  RGB m(0.0);
  double se = 0;
  for (size_t i = 0; i < size_t(W) * H; ++i)
    for (int ch = 0; ch < 3; ++ch) {
      m[ch] += img.rgb[3 * i + ch];
      se += img.stdErr[3 * i + ch];
    }
  st.mean = m * (1.0 / (double(W) * H));
  st.meanStdErr = se / (3.0 * W * H);
  return img;
}

} // namespace rg
