#pragma once
// The image loop of the final gather: tiles in parallel (TBB), per pixel a counter-based random
// stream (seed, pixel), stratified camera samples and gather strata, the running mean and
// variance per channel (Welford), and the ray counts. Identical for any thread count.
#include "io/Image.h"

namespace rg {
class Gatherer;
struct GatherStats;

/// Renders g's image with g's options; fills st (rays, samples, time, mean, tables).
Image renderTiles(const Gatherer& g, GatherStats& st);

} // namespace rg
