// Portable random helpers for core/learn and core/train: the same numbers on every standard
// library (the <random> distributions are implementation-defined, the engines are not).
#ifndef LCPLAN_LEARN_RANDOM_H_
#define LCPLAN_LEARN_RANDOM_H_

#include <cstdint>
#include <random>

namespace lcplan::learn {

// Uniform in [0, 1), 53 random bits.
inline double UniformUnit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform in [lo, hi).
inline double UniformIn(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * UniformUnit(rng);
}

// SplitMix64: derives independent seeds for sub-streams (e.g. per worker chunk) from one seed.
inline uint64_t MixSeed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace lcplan::learn

#endif  // LCPLAN_LEARN_RANDOM_H_
