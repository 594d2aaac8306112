#pragma once
// Random numbers of the RadGather Core: PCG32 and a 64-bit hash for counter-based streams, so
// that every result is the same for a seed whatever the thread count.
#include <cstdint>

namespace rg {

/// PCG32 (O'Neill 2014, "PCG: A family of simple fast space-efficient statistically good
/// algorithms for random number generation"): 64-bit LCG state, XSH-RR output permutation.
/// (seed, stream) follow the reference pcg32_srandom_r, so Rng(42, 54) reproduces the reference
/// demo's output. Different streams are independent sequences; derive them from ids with
/// hashCombine (e.g. Rng(hashCombine(pixel, pass), element)).
struct Rng {
  static constexpr uint64_t kDefaultSeed = 0x853c49e6748fea9bULL;
  static constexpr uint64_t kDefaultStream = 0xda3e39cb94b95bdbULL;

  explicit Rng(uint64_t seed = kDefaultSeed, uint64_t stream = kDefaultStream) { setSeed(seed, stream); }

  void setSeed(uint64_t seed, uint64_t stream) {
    state = 0u;
    inc = (stream << 1u) | 1u;
    next();
    state += seed;
    next();
  }

  /// Next 32 uniformly distributed random bits.
  uint32_t next() {
    uint64_t old = state;
    state = old * kMult + inc;
    uint32_t xorshifted = static_cast<uint32_t>(((old >> 18u) ^ old) >> 27u);
    uint32_t rot = static_cast<uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((~rot + 1u) & 31u));
  }

  /// Uniform double in [0,1) with 53 random bits (two outputs); the largest value is 1 - 2^-53.
  double uniform() {
    uint64_t hi = next() >> 5;  // 27 bits
    uint64_t lo = next() >> 6;  // 26 bits
    return static_cast<double>((hi << 26) | lo) * 0x1p-53;
  }

  /// Jump the state forward (or backward, for negative delta) by delta outputs of next() in
  /// O(log delta) (Brown 1994, "Random number generation with arbitrary strides").
  void advance(int64_t delta);

  uint64_t state = 0, inc = 1;

private:
  static constexpr uint64_t kMult = 0x5851f42d4c957f2dULL;
};

/// Hash two 64-bit values into one (splitmix64 finaliser, Steele et al. 2014), for deriving
/// seeds and streams from ids. Deterministic, not commutative: hashCombine(a,b) != hashCombine(b,a)
/// in general.
uint64_t hashCombine(uint64_t a, uint64_t b);

} // namespace rg
