#pragma once
// Methods A-D of the paper (section 3, step 2): how one term integral_{A_j} L~ G dA_y of a chosen
// link j is estimated. Each method is a strategy that yields a sample (a point y on j with its
// weight, value over pdf, or an exact value that needs no ray); one shadow-ray path, the
// kernel's, then tests y's visibility.
#include "gather/GatherKernel.h"
#include <string>

namespace rg {

enum class Method { A, B, C, D };  ///< area, solid angle, cosine-box rejection, analytic
const char* methodName(Method m);
/// Parses A, B, C, D (case-insensitive); throws rg::Error.
Method parseMethod(const std::string& s);

/// How the link choice treats the three colour channels: one pdf from the summed channels, or
/// the balance heuristic over the channels' pdfs.
enum class ColourMode { Sum, Balance };
const char* colourName(ColourMode c);
/// Parses sum, balance (case-insensitive); throws rg::Error.
ColourMode parseColour(const std::string& s);

/// Step 1 of the paper's section 3: a link of the table chosen with P_j ~ F_pj vis_pj L_j, by
/// the summed channels or (Balance) by one channel allotted in proportion to P^c, the pixel's
/// samples stratified over the choice (c.stratum of c.strata). Returns the entry (-1: none) and
/// its probability pj, the mixture's (linkChoicePmf).
int chooseLink(const LinkTable& tb, ColourMode colour, SampleContext& c, double& pj);
/// Balance: the channel whose table chooseLink draws from, for u uniform in [0, 1): channel c
/// with probability P^c / sum P (a non-empty one).
int chooseChannel(const LinkTable& tb, double u);
/// The probability that chooseLink returns entry j.
double linkChoicePmf(const LinkTable& tb, int j, ColourMode colour);

/// The term to estimate: the link's source element, whether the solver proved it fully
/// visible, the weight that multiplies the estimate (1/P_j when the link was chosen with
/// probability P_j), and whether the sampler may take the pixel's stratified pair c.u (else
/// it draws its own numbers from c.rng).
struct LinkTerm {
  int source = -1;
  bool full = false;
  double weight = 1.0;
  bool stratified = false;
};

/// What a method yields before visibility: `value` (weight * the term's estimate) at the point
/// y (normal ny) on the source; `ray` tells whether y's visibility must still be tested.
struct LinkSample {
  RGB value{0.0};
  Vec3 y{0.0}, ny{0.0};
  bool ray = false;
};

/// A cluster source's term (whatever the method): a patch j of the cluster chosen by A_j L_j
/// (GatherKernel::clusterPatch), a leaf of it by area, a point uniform in the leaf; value =
/// weight * L~(y) G(x, y) / p(y) with p(y) = pdf_j / A_j the area density, returned in pdfArea.
/// With minusEmission, L~ - L~e (and the kernel must weigh the patches so: its `indirect`).
LinkSample sampleClusterTerm(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, SampleContext& c,
                             bool minusEmission, double& pdfArea);

/// A sample of the term by method m (D for a link that is not proven full, and C when no try is
/// accepted within maxRejection, fall back to B, which keeps the estimate unbiased).
LinkSample sampleLink(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, Method m, int maxRejection,
                      SampleContext& c);
/// sampleLink, then its shadow ray: one unbiased estimate of weight * integral L~ G dA_y.
RGB estimateLink(const GatherKernel& k, const GatherPoint& p, const LinkTerm& t, Method m, int maxRejection,
                 SampleContext& c);

} // namespace rg
