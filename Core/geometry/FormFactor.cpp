#include "geometry/FormFactor.h"
#include "geometry/SolidAngle.h"
#include <algorithm>

namespace rg {

double formFactorPointPolygon(const Vec3& x, const Vec3& nx, const Polygon& p) {
  // Lambert's contour formula with horizon clipping (geometry/SolidAngle; method D uses it too).
  return formFactorPointPolygon(x, nx, p, FrontTest(p));
}

double formFactorPointPolygon(const Vec3& x, const Vec3& nx, const Polygon& p, const FrontTest& front) {
  return std::clamp(projectedSolidAngle(x, nx, p, front) / kPi, 0.0, 1.0);
}

namespace {
struct GL { double x[8], w[8]; };
// Gauss-Legendre nodes and weights on [0,1], computed by Newton iteration (double).
const GL& gaussLegendre(int n) {
  static GL tables[9];
  static bool init = [] {
    for (int m = 1; m <= 8; ++m) {
      for (int i = 0; i < m; ++i) {
        double z = std::cos(kPi * (i + 0.75) / (m + 0.5)), pp = 0;
        for (int it = 0; it < 100; ++it) {
          double p1 = 1, p2 = 0;
          for (int j = 1; j <= m; ++j) {
            double p3 = p2;
            p2 = p1;
            p1 = ((2.0 * j - 1) * z * p2 - (j - 1.0) * p3) / j;
          }
          pp = m * (z * p1 - p2) / (z * z - 1);
          double dz = p1 / pp;
          z -= dz;
          if (std::abs(dz) < 1e-16) break;
        }
        tables[m].x[i] = 0.5 * (1 - z);
        tables[m].w[i] = 1.0 / ((1 - z * z) * pp * pp);  // = 2/((1-z^2)p'^2) / 2
      }
    }
    return true;
  }();
  (void)init;
  return tables[std::clamp(n, 1, 8)];
}
} // namespace

void gaussPoints(const Polygon& p, int order, std::vector<QuadPoint>& out) {
  out.clear();
  const GL& g = gaussLegendre(order);
  const int n = std::clamp(order, 1, 8);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double u = g.x[i], v = g.x[j], w = g.w[i] * g.w[j];
      if (p.n == 4) {
        Vec3 pt = (1 - u) * (1 - v) * p.v[0] + u * (1 - v) * p.v[1] + u * v * p.v[2] + (1 - u) * v * p.v[3];
        Vec3 du = (1 - v) * (p.v[1] - p.v[0]) + v * (p.v[2] - p.v[3]);
        Vec3 dv = (1 - u) * (p.v[3] - p.v[0]) + u * (p.v[2] - p.v[1]);
        out.push_back({pt, w * glm::length(glm::cross(du, dv))});
      } else {
        // Duffy: (u,v) -> barycentric (u, v(1-u)); Jacobian (1-u) * 2A.
        Vec3 e1 = p.v[1] - p.v[0], e2 = p.v[2] - p.v[0];
        Vec3 pt = p.v[0] + u * e1 + v * (1 - u) * e2;
        out.push_back({pt, w * (1 - u) * glm::length(glm::cross(e1, e2))});
      }
    }
}

double formFactorPolygonPolygon(const Polygon& r, const Polygon& s, int order, double& fmin,
                                double& fmax) {
  thread_local std::vector<QuadPoint> pts;
  gaussPoints(r, order, pts);
  const Vec3 nr = r.normal();
  double sum = 0, wsum = 0;
  fmin = HUGE_VAL;
  fmax = 0;
  for (const auto& q : pts) {
    double f = formFactorPointPolygon(q.p, nr, s);
    fmin = std::min(fmin, f);
    fmax = std::max(fmax, f);
    sum += q.w * f;
    wsum += q.w;
  }
  if (pts.empty()) fmin = 0;
  return wsum > 0 ? sum / wsum : 0.0;
}

double formFactorPolygonPolygon(const Polygon& r, const Polygon& s, int order) {
  double a, b;
  return formFactorPolygonPolygon(r, s, order, a, b);
}

namespace {
// Distance from x to the convex polygon p (its plane inside, else its nearest edge).
double distanceToPolygon(const Vec3& x, const Polygon& p) {
  const Vec3 n = p.normal();
  const double h = glm::dot(x - p.v[0], n);
  const Vec3 y = x - h * n;  // x projected onto the plane
  bool inside = true;
  double best = HUGE_VAL;
  for (int i = 0; i < p.n; ++i) {
    const Vec3& a = p.v[size_t(i)];
    const Vec3& b = p.v[size_t((i + 1) % p.n)];
    if (glm::dot(glm::cross(b - a, y - a), n) < 0) inside = false;
    const Vec3 ab = b - a;
    const double t = std::clamp(glm::dot(x - a, ab) / std::max(glm::dot(ab, ab), 1e-300), 0.0, 1.0);
    const Vec3 d = x - (a + t * ab);
    best = std::min(best, glm::dot(d, d));
  }
  return inside ? std::abs(h) : std::sqrt(best);
}
} // namespace

namespace {
double radiusAbout(const Polygon& r, const Vec3& c) { return std::sqrt(r.radius2About(c)); }
int nearOrder(int order) { return std::min(8, order + 3); }
}  // namespace

int nearFieldOrder(const Polygon& r, const Polygon& s, int order) {
  const Vec3 c = r.centroid();
  return distanceToPolygon(c, s) < 2 * radiusAbout(r, c) ? nearOrder(order) : order;
}

ReceiverFormFactors::ReceiverFormFactors(const Polygon& r, int order)
    : centroid_(r.centroid()), normal_(r.normal()), radius_(radiusAbout(r, r.centroid())) {
  gaussPoints(r, order, base_);
  if (nearOrder(order) != order) gaussPoints(r, nearOrder(order), near_);
  else near_ = base_;
  if (order > 2) gaussPoints(r, 2, mid_);
  else mid_ = base_;
}

PreparedSource::PreparedSource(const Polygon& p) : poly(&p), front(p) {
  radius = std::sqrt(p.radius2About(front.centre));
}

double ReceiverFormFactors::ratio(const Polygon& s) const {
  return radius_ > 0 ? distanceToPolygon(centroid_, s) / radius_ : HUGE_VAL;
}

double ReceiverFormFactors::ratio(const PreparedSource& s) const {
  if (!(radius_ > 0)) return HUGE_VAL;
  if (s.front.valid) {
    const double bound = (glm::length(centroid_ - s.front.centre) - s.radius) / radius_;
    if (bound >= kFarRatio) return bound;
  }
  return distanceToPolygon(centroid_, *s.poly) / radius_;
}

double ReceiverFormFactors::to(const PreparedSource& src, double ratio, Tier tier) const {
  // As formFactorPolygonPolygon: the same points in the same order, summed the same way.
  const Polygon& s = *src.poly;
  if (ratio >= kNearRatio && tier == Tier::Far && base_.size() > 1)
    return formFactorPointPolygon(centroid_, normal_, s, src.front);  // the centroid, exact to degree 1
  const std::vector<QuadPoint>& pts = ratio < kNearRatio ? near_ : tier == Tier::Mid || tier == Tier::Far ? mid_ : base_;
  double sum = 0, wsum = 0;
  for (const auto& q : pts) {
    sum += q.w * formFactorPointPolygon(q.p, normal_, s, src.front);
    wsum += q.w;
  }
  return wsum > 0 ? sum / wsum : 0.0;
}

bool mayFaceEachOther(const Polygon& a, const Vec3& na, const Polygon& b, const Vec3& nb) {
  auto anyInFront = [](const Polygon& p, const Vec3& o, const Vec3& n) {
    double scale = 0;
    for (int k = 0; k < p.n; ++k) scale = std::max(scale, glm::length(p.v[k] - o));
    for (int k = 0; k < p.n; ++k)
      if (glm::dot(p.v[k] - o, n) > 1e-12 * scale) return true;
    return false;
  };
  return anyInFront(b, a.v[0], na) && anyInFront(a, b.v[0], nb);
}

} // namespace rg
