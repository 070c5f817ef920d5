#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace nbv {

// Stable 64-bit hash (FNV-1a) of a name, identical on every platform and build.
std::uint64_t StableHash(std::string_view text);
// FNV-1a continued from the hash `h` of the bytes before: StableHash(a + b) ==
// StableHashAppend(StableHash(a), b), for hashing data piece by piece.
std::uint64_t StableHashAppend(std::uint64_t h, std::string_view bytes);
// A 64-bit hash as 16 lowercase hex digits.
std::string HashHex(std::uint64_t h);

// Seed of a component derived from the trial seed and the component's name, so that adding a
// random draw in one component never shifts the numbers of another.
std::uint64_t DeriveSeed(std::uint64_t seed, std::string_view component);

// Deterministic random numbers: xoshiro256** seeded through SplitMix64. The distributions are
// written here, not taken from <random>, because the standard ones differ between libraries.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t NextU64();
  // Uniform in [0, 1), 53 bits.
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi);
  // Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t UniformIndex(std::uint64_t n);
  // Standard normal (Marsaglia polar method), then scaled.
  double Normal(double mean = 0.0, double stddev = 1.0);
  // The next n draws of Normal() at once, for callers that draw many: whatever mean and stddev
  // each call would be given, the i-th of the next n calls of Normal(mean, stddev) would return
  // mean + stddev * a[i] * b[i] (evaluated left to right) bit for bit, and the generator is left
  // as those n calls leave it (the second draw of a pair is kept for the next call). The polar
  // method's logarithms run in a loop of their own, not one per call behind its rejection branch.
  void NormalParts(size_t n, double* a, double* b);
  // True with probability p.
  bool Bernoulli(double p);

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace nbv
