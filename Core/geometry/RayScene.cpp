#include "geometry/RayScene.h"
#include "Error.h"

#include <embree3/rtcore.h>
#include <cfloat>
#include <string>

namespace rg {

struct RayScene::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<int> primToPoly;
};

static void embreeError(void*, RTCError code, const char* str) {
  // Errors are raised as exceptions at the call sites that can detect them; this only keeps
  // Embree from printing to stderr on its own.
  (void)code; (void)str;
}

RayScene::RayScene(const std::vector<Polygon>& polys) : impl_(std::make_unique<Impl>()) {
  for (const auto& p : polys)
    for (int k = 0; k < p.n; ++k) bounds_.extend(p.v[k]);
  if (polys.empty() || bounds_.empty()) throw Error("ray scene: no geometry");
  centre_ = 0.5 * (bounds_.lo + bounds_.hi);
  // After centring, coordinates are at most diag/2; float resolution there is
  // ~diag*6e-8. The offset is a safe multiple of that, and tiny against any patch.
  offset_ = 256.0 * FLT_EPSILON * bounds_.diagonal();

  impl_->device = rtcNewDevice(nullptr);
  if (!impl_->device) throw Error("Embree: cannot create a device", ErrorKind::Internal);
  rtcSetDeviceErrorFunction(impl_->device, embreeError, nullptr);
  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  size_t ntri = 0;
  for (const auto& p : polys) ntri += (p.n == 4 ? 2 : 1);
  RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), ntri * 3));
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
      geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), ntri));
  if (!vb || !ib) throw Error("Embree: cannot allocate geometry buffers", ErrorKind::Internal);
  impl_->primToPoly.reserve(ntri);
  size_t t = 0;
  auto put = [&](const Vec3& a, const Vec3& b, const Vec3& c, int poly) {
    const Vec3* v[3] = {&a, &b, &c};
    for (int k = 0; k < 3; ++k) {
      Vec3 q = *v[k] - centre_;
      vb[9 * t + 3 * k + 0] = static_cast<float>(q.x);
      vb[9 * t + 3 * k + 1] = static_cast<float>(q.y);
      vb[9 * t + 3 * k + 2] = static_cast<float>(q.z);
      ib[3 * t + k] = static_cast<unsigned>(3 * t + k);
    }
    impl_->primToPoly.push_back(poly);
    ++t;
  };
  for (size_t i = 0; i < polys.size(); ++i) {
    const auto& p = polys[i];
    put(p.v[0], p.v[1], p.v[2], static_cast<int>(i));
    if (p.n == 4) put(p.v[0], p.v[2], p.v[3], static_cast<int>(i));
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(impl_->scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(impl_->scene);
  RTCError err = rtcGetDeviceError(impl_->device);
  if (err != RTC_ERROR_NONE) throw Error("Embree: scene build failed (code " + std::to_string(err) + ")");
}

void* RayScene::embreeScene() const { return impl_->scene; }

RayScene::~RayScene() {
  if (impl_->scene) rtcReleaseScene(impl_->scene);
  if (impl_->device) rtcReleaseDevice(impl_->device);
}

static void fillRay(RTCRay& r, const Vec3& o, const Vec3& d, double tmax) {
  r.org_x = static_cast<float>(o.x);
  r.org_y = static_cast<float>(o.y);
  r.org_z = static_cast<float>(o.z);
  r.dir_x = static_cast<float>(d.x);
  r.dir_y = static_cast<float>(d.y);
  r.dir_z = static_cast<float>(d.z);
  r.tnear = 0.0f;
  r.tfar = tmax >= double(FLT_MAX) ? FLT_MAX : static_cast<float>(tmax);
  r.mask = 0xFFFFFFFFu;
  r.time = 0.0f;
  r.flags = 0;
}

RayScene::Hit RayScene::intersect(const Vec3& o, const Vec3& d, double tmax) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRayHit rh;
  fillRay(rh.ray, o - centre_, d, tmax);
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->scene, &ctx, &rh);
  Hit h;
  if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) {
    h.prim = impl_->primToPoly[rh.hit.primID];
    h.t = rh.ray.tfar;
    h.p = o + h.t * d;
  }
  return h;
}

bool RayScene::occluded(const Vec3& o, const Vec3& d, double tmax) const {
  if (!(tmax > 0)) return false;
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  RTCRay r;
  fillRay(r, o - centre_, d, tmax);
  rtcOccluded1(impl_->scene, &ctx, &r);
  return r.tfar < 0.0f;  // Embree sets tfar = -inf on a hit
}

bool RayScene::shadowSegment(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny, Vec3& o,
                             Vec3& d, double& tmax) const {
  Vec3 v = y - x;
  double dist = glm::length(v);
  if (!(dist > 2 * offset_)) return false;  // closer than the offset: nothing fits between
  v /= dist;
  o = spawn(x, nx, v);
  Vec3 e = spawn(y, ny, -v);
  Vec3 de = e - o;
  double len = glm::length(de);
  if (!(len > offset_)) return false;
  d = de / len;
  tmax = len - offset_;
  return true;
}

bool RayScene::visible(const Vec3& x, const Vec3& nx, const Vec3& y, const Vec3& ny) const {
  Vec3 o, d;
  double tmax;
  if (!shadowSegment(x, nx, y, ny, o, d, tmax)) return true;
  return !occluded(o, d, tmax);
}

void RayScene::occluded16(const Vec3* o, const Vec3* d, const double* tmax, int n, bool* blocked) const {
  alignas(64) RTCRay16 r;
  alignas(64) int valid[16];
  for (int k = 0; k < 16; ++k) {
    const int i = k < n ? k : 0;
    const Vec3 oc = o[i] - centre_;
    valid[k] = k < n && tmax[i] > 0 ? -1 : 0;
    r.org_x[k] = static_cast<float>(oc.x);
    r.org_y[k] = static_cast<float>(oc.y);
    r.org_z[k] = static_cast<float>(oc.z);
    r.dir_x[k] = static_cast<float>(d[i].x);
    r.dir_y[k] = static_cast<float>(d[i].y);
    r.dir_z[k] = static_cast<float>(d[i].z);
    r.tnear[k] = 0.0f;
    r.tfar[k] = static_cast<float>(tmax[i]);
    r.mask[k] = 0xFFFFFFFFu;
    r.time[k] = 0.0f;
    r.flags[k] = 0;
  }
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  rtcOccluded16(valid, impl_->scene, &ctx, &r);
  for (int k = 0; k < n; ++k) blocked[k] = valid[k] && r.tfar[k] < 0.0f;
}

} // namespace rg
