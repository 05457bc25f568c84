#pragma once
// SplitMix64 (Steele, Lea & Flood 2014, "Fast splittable pseudorandom number generators"): a
// fixed, portable generator, so a seed gives the same numbers on every platform and compiler
// (std:: distributions are implementation-defined). Used for the jittered / Poisson sample
// patterns (core/sample_patterns) and the light-map bake's per-texel streams (ref/lightmap_bake).
#include <cstdint>

namespace moire {

struct SplitMix64 {
  uint64_t s;
  uint64_t next() {
    uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in [0, 1): the top 24 bits, exactly representable as a float.
  float uniform() { return static_cast<float>(next() >> 40) * (1.0f / 16777216.0f); }
};

}  // namespace moire
