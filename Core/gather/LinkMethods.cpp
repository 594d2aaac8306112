#include "gather/LinkMethods.h"
#include "Error.h"
#include "radiosity/Radiosity.h"

#include <cctype>

namespace rg {

const char* methodName(Method m) { return m == Method::A ? "A" : m == Method::B ? "B" : m == Method::C ? "C" : "D"; }

Method parseMethod(const std::string& s) {
  if (s.size() == 1) {
    switch (std::tolower(static_cast<unsigned char>(s[0]))) {
      case 'a': return Method::A;
      case 'b': return Method::B;
      case 'c': return Method::C;
      case 'd': return Method::D;
    }
  }
  throw Error("unknown method '" + s + "' (A, B, C, D)");
}

int chooseLink(const LinkTable& tb, ColourMode colour, SampleContext& c, double& pj) {
  pj = 0;
  if (tb.empty[3]) return -1;
  const double uc = c.strata > 1 ? (c.stratum + c.rng.uniform()) / c.strata : c.rng.uniform();
  if (colour == ColourMode::Sum) return tb.sample(3, uc, pj);
  // Balance heuristic (Veach & Guibas 1995) over the three channel pdfs, with the pixel's
  // samples allotted to the channels in proportion to P^c (stratified over the pixel):
  // weight 1 / sum_c (n_c/N) P^c_j.
  const int ch = chooseChannel(tb, uc);
  double unused;
  const int j = tb.sample(ch, c.rng.uniform(), unused);
  pj = linkChoicePmf(tb, j, colour);
  return j;
}

int chooseChannel(const LinkTable& tb, double u) {
  const double tot = tb.P.sum();
  double acc = 0;
  int ch = 2;
  for (int ci = 0; ci < 3; ++ci) {
    acc += tb.P[ci] / tot;
    if (u < acc) { ch = ci; break; }
  }
  while (tb.empty[ch]) ch = (ch + 1) % 3;
  return ch;
}

double linkChoicePmf(const LinkTable& tb, int j, ColourMode colour) {
  const auto& pm = tb.entries[j].pmf;
  if (colour == ColourMode::Sum) return pm[3];
  return (tb.P[0] * pm[0] + tb.P[1] * pm[1] + tb.P[2] * pm[2]) / tb.P.sum();
}

namespace {

// A: a point uniform in j's area. Descend to a leaf choosing children by area (one uniform,
// remapped at each level), then uniform in the leaf; no point location is needed. The estimate
// is A_j L cos(theta_x) cos(theta_y) / r^2.
LinkSample methodA(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, SampleContext& c) {
  const auto& el = k.elements();
  const Element& j = el[t.source];
  LinkSample s;
  double u0 = c.rng.uniform();
  const int leaf = k.areaLeaf(t.source, u0);
  double u1, u2;
  if (t.stratified) { u1 = c.u[0]; u2 = c.u[1]; }  // the pixel's stratified pair
  else { u1 = c.rng.uniform(); u2 = c.rng.uniform(); }  // fixed order: argument order is unspecified
  Vec3 y = el[leaf].poly.sampleUniform(u1, u2, k.firstTriangle(leaf));
  Vec3 d = y - p.x;
  double r2 = glm::dot(d, d);
  if (!(r2 > 0)) return s;
  double r = std::sqrt(r2);
  double cx = glm::dot(d, p.n) / r, cy = -glm::dot(d, j.normal) / r;
  if (cx <= 0 || cy <= 0) return s;
  s.value = el[leaf].L * (t.weight * j.area * cx * cy / r2);
  s.y = y;
  s.ny = j.normal;
  s.ray = true;
  return s;
}

// B: a direction uniform in j's solid angle; the estimate is Omega_j L cos(theta_x).
LinkSample methodB(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, bool stratified, SampleContext& c) {
  const Element& j = k.elements()[t.source];
  LinkSample s;
  SolidAngleSampler local;
  const SolidAngleSampler& sa = k.solidAngleSampler(p.x, t.source, c, local);
  if (!sa.valid()) return s;
  double u1, u2;
  if (stratified) { u1 = c.u[0]; u2 = c.u[1]; }  // the pixel's stratified pair
  else { u1 = c.rng.uniform(); u2 = c.rng.uniform(); }
  Vec3 d = sa.sample(u1, u2);
  double cs = glm::dot(d, p.n);
  if (cs <= 0) return s;
  double dist;
  RGB L = k.sampleTerm(p.x, t.source, d, dist);
  if (!(dist > 0)) return s;
  s.value = L * (t.weight * sa.solidAngle() * cs);
  s.y = p.x + dist * d;
  s.ny = j.normal;
  s.ray = true;
  return s;
}

// C: cosine-weighted in the (theta,phi) box around j, rejected until the direction hits j; an
// accepted sample estimates the term as L * projectedSolidAngle(j). `accepted` is false when no
// try of maxRejection hit j.
LinkSample methodC(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, int maxRejection, SampleContext& c,
                   bool& accepted) {
  const Element& j = k.elements()[t.source];
  LinkSample s;
  CosineBoxSampler local;
  double psa = -1;
  const CosineBoxSampler& cb = k.cosineBoxSampler(p.x, p.n, t.source, c, local, psa);
  accepted = true;
  if (!cb.valid()) return s;  // j is behind x or below its horizon: the term is 0
  accepted = false;
  Vec3 d = cb.sampleRejection(c.rng, maxRejection, &accepted);
  if (!accepted) return s;
  double dist;
  RGB L = k.sampleTerm(p.x, t.source, d, dist);
  if (!(dist > 0)) return s;
  s.value = L * (t.weight * (psa >= 0 ? psa : cb.polygonProjectedSolidAngle()));
  s.y = p.x + dist * d;
  s.ny = j.normal;
  s.ray = true;
  return s;
}

} // namespace

LinkSample sampleClusterTerm(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, SampleContext& c,
                             bool minusEmission, double& pdfArea) {
  const auto& el = k.elements();
  LinkSample s;
  pdfArea = 0;
  double u0 = c.rng.uniform(), pdfPatch;
  const int j = k.clusterPatch(clusterOfRef(t.source), u0, pdfPatch);
  if (j < 0) return s;  // a black cluster: its term is 0
  const int leaf = k.areaLeaf(j, u0);
  double u1, u2;
  if (t.stratified) { u1 = c.u[0]; u2 = c.u[1]; }
  else { u1 = c.rng.uniform(); u2 = c.rng.uniform(); }
  const Vec3 y = el[leaf].poly.sampleUniform(u1, u2, k.firstTriangle(leaf));
  pdfArea = pdfPatch / el[j].area;
  const Vec3 d = y - p.x;
  const double r2 = glm::dot(d, d);
  if (!(r2 > 0) || !(pdfArea > 0)) return s;
  const double r = std::sqrt(r2);
  const double cx = glm::dot(d, p.n) / r, cy = -glm::dot(d, el[j].normal) / r;
  if (cx <= 0 || cy <= 0) return s;
  const RGB L = minusEmission ? el[leaf].L - el[leaf].Le : el[leaf].L;
  s.value = L * (t.weight * cx * cy / (r2 * pdfArea));
  s.y = y;
  s.ny = el[j].normal;
  s.ray = true;
  return s;
}

LinkSample sampleLink(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, Method m, int maxRejection,
                      SampleContext& c) {
  if (isClusterRef(t.source)) {
    double pdfArea;
    return sampleClusterTerm(k, p, t, c, false, pdfArea);
  }
  switch (m) {
    case Method::D:
      if (t.full) {  // proven fully visible: the exact term, no ray
        LinkSample s;
        s.value = k.analyticTerm(p.x, p.n, t.source) * t.weight;
        return s;
      }
      return methodB(k, p, t, t.stratified, c);  // D needs a fully visible link; otherwise sample it
    case Method::A: return methodA(k, p, t, c);
    case Method::C: {
      bool accepted;
      LinkSample s = methodC(k, p, t, maxRejection, c, accepted);
      if (accepted) return s;
      // No acceptance within maxRejection tries: an independent method-B estimate of the same
      // term keeps the estimator unbiased.
      return methodB(k, p, t, false, c);
    }
    case Method::B: break;
  }
  return methodB(k, p, t, t.stratified, c);
}

RGB estimateLink(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, Method m, int maxRejection,
                 SampleContext& c) {
  LinkSample s = sampleLink(k, p, t, m, maxRejection, c);
  if (!s.ray) return s.value;
  return k.shadowed(p.x, p.n, s.y, s.ny, s.value, c);
}

} // namespace rg
