#include "gather/Gather.h"
#include "Options.h"
#include "Error.h"
#include "radiosity/Radiosity.h"
#include "gather/Estimator.h"
#include "gather/TileRenderer.h"

#include <cctype>
#include <cmath>

namespace rg {

const char* colourName(ColourMode c) { return c == ColourMode::Sum ? "sum" : "balance"; }

ColourMode parseColour(const std::string& s0) {
  std::string s = s0;
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (s == "sum") return ColourMode::Sum;
  if (s == "balance") return ColourMode::Balance;
  throw Error("unknown colour mode '" + s0 + "' (sum, balance)");
}

// ---------------------------------------------------------------------------------------------
// Camera
// ---------------------------------------------------------------------------------------------
PinholeCamera::PinholeCamera(const Camera& c, int w, int h) : width(w), height(h) {
  if (w < 1 || h < 1 || w > 65536 || h > 65536) throw Error("image size must be in 1..65536");
  if (int64_t(w) * h > (int64_t(1) << 27)) throw Error("image larger than 2^27 pixels (3.5 GiB of channels)");
  if (!(c.fovyDeg > 0 && c.fovyDeg < 180)) throw Error("camera field of view must be in (0,180) degrees");
  eye = c.eye;
  Vec3 f = c.target - c.eye;
  if (!(glm::length(f) > 0) || !std::isfinite(glm::length(f))) throw Error("camera target equals its position");
  forward = glm::normalize(f);
  Vec3 r = glm::cross(forward, c.up);
  if (!(glm::length(r) > 1e-12)) throw Error("camera up vector is parallel to the view direction");
  right = glm::normalize(r);
  up = glm::cross(right, forward);
  tanHalf = std::tan(0.5 * c.fovyDeg * kPi / 180.0);
  aspect = double(w) / double(h);
}

Vec3 PinholeCamera::direction(double px, double py) const {
  double sx = (2.0 * px / width - 1.0) * tanHalf * aspect;
  double sy = (1.0 - 2.0 * py / height) * tanHalf;
  return glm::normalize(forward + sx * right + sy * up);
}

void Gatherer::validate(const GatherOptions& o) {
  rg::validate(o);  // the option table's ranges and choices (Options.h)
  if (o.tile < 1) throw Error("tile size must be >= 1");
  const bool nee = findEstimator(o.estimator).name == std::string("nee");
  if (o.bounces > 1 && !nee)
    throw Error("bounces > 1 is implemented for the nee estimator only (got " + o.estimator + ")");
  if (o.nearFactor > 0 && !nee)
    throw Error("near-factor is implemented for the nee estimator only (got " + o.estimator + ")");
  if (o.unbiased > 0 && !nee)
    throw Error("unbiased is implemented for the nee estimator only (got " + o.estimator + ")");
  if (o.controlTerms > 0 && !nee)
    throw Error("control-terms is implemented for the nee estimator only (got " + o.estimator + ")");
  if (int64_t(o.spp) * o.hitSamples > (int64_t(1) << 24))
    throw Error("samples per pixel times gather samples per hit must be at most 16777216");
  if (nee && int64_t(o.spp) * o.hitSamples * o.indirectSamples > (int64_t(1) << 24))
    throw Error("nee: samples per pixel times gather samples per hit times indirect samples must be at most "
                "16777216 (each pixel stratifies that many direction pairs)");
  PinholeCamera check(o.camera, o.width, o.height);
  (void)check;
}

Gatherer::Gatherer(const RadiositySolver& s, GatherOptions opt) : Gatherer(s.solution(), std::move(opt)) {}

Gatherer::Gatherer(const RadiositySolution& s, GatherOptions opt) : s_(s), opt_(std::move(opt)) {
  validate(opt_);
  info_ = &findEstimator(opt_.estimator);
  opt_.estimator = info_->name;  // canonical spelling
  kernel_ = std::make_unique<GatherKernel>(s_, opt_.occludedWeight, info_->indirectTables, opt_.controlTerms);
  if (opt_.read != GatherOptions::Read::Flat && opt_.estimator == "nee")
    kernel_->enableLinearRead(opt_.read == GatherOptions::Read::Gathered, opt_.seed);
  if (info_->make) estimator_ = info_->make(*kernel_, opt_);
  else display_ = info_->makeDisplay(*kernel_, opt_);
}

Gatherer::~Gatherer() = default;

RGB Gatherer::irradiance(const GatherPoint& p, SampleContext& c) const {
  return estimator_ ? estimator_->irradiance(p, c) : RGB(0.0);
}

bool Gatherer::wantsCoverage() const { return estimator_ && estimator_->wantsCoverage(); }

int Gatherer::directionPairs() const { return estimator_ ? estimator_->directionPairs() : 1; }

void Gatherer::plan(const std::vector<float>& samplesPerLeaf) const {
  if (estimator_) estimator_->plan(samplesPerLeaf);
}

RGB Gatherer::radiance(const GatherPoint& p, SampleContext& c) const {
  if (display_) return display_->radiance(p);
  const Element& e = s_.elements()[p.leaf];
  RGB I = estimator_->irradiance(p, c);
  return e.Le + e.rho * I * (1.0 / kPi);
}

Image Gatherer::render() { return renderTiles(*this, stats_); }

} // namespace rg
