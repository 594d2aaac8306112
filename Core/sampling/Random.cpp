// Random numbers (see Random.h).
#include "sampling/Random.h"

namespace rg {
namespace {
/// splitmix64 (Steele, Lea, Flood 2014): one step of the generator, used as a 64-bit mixer.
inline uint64_t splitmix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}
} // namespace

// =============================================================================================
// Rng
// =============================================================================================

void Rng::advance(int64_t idelta) {
  // Brown 1994: the LCG step s -> M s + C composed delta times is s -> accM s + accC; build it
  // by repeated squaring. A negative delta is a jump of 2^64 - |delta| (the period is 2^64).
  uint64_t curMult = kMult, curPlus = inc, accMult = 1u, accPlus = 0u;
  uint64_t delta = static_cast<uint64_t>(idelta);
  while (delta > 0) {
    if (delta & 1u) {
      accMult *= curMult;
      accPlus = accPlus * curMult + curPlus;
    }
    curPlus = (curMult + 1u) * curPlus;
    curMult *= curMult;
    delta >>= 1u;
  }
  state = accMult * state + accPlus;
}

uint64_t hashCombine(uint64_t a, uint64_t b) {
  // Mix each input separately (different offsets make the function non-symmetric), then mix
  // the combination, so that nearby ids give unrelated results.
  return splitmix64(splitmix64(a) ^ splitmix64(b ^ 0x2545f4914f6cdd1dULL));
}

} // namespace rg
