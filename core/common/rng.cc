#include "core/common/rng.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>

#include "core/common/check.h"

namespace nbv {
namespace {

std::uint64_t SplitMix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t RotateLeft(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

// One xoshiro256** step of the state s.
inline std::uint64_t Step(std::uint64_t* s) {
  const std::uint64_t result = RotateLeft(s[1] * 5, 7) * 9;
  const std::uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = RotateLeft(s[3], 45);
  return result;
}

// Uniform in [0, 1) and in [lo, hi) from the state s.
inline double UnitFrom(std::uint64_t* s) { return static_cast<double>(Step(s) >> 11) * 0x1.0p-53; }
inline double UniformFrom(std::uint64_t* s, double lo, double hi) {
  return lo + (hi - lo) * UnitFrom(s);
}

}  // namespace

std::uint64_t StableHash(std::string_view text) {
  return StableHashAppend(0xcbf29ce484222325ULL, text);
}

std::uint64_t StableHashAppend(std::uint64_t h, std::string_view bytes) {
  for (const char c : bytes) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string HashHex(std::uint64_t h) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016" PRIx64, h);
  return hex;
}

std::uint64_t DeriveSeed(std::uint64_t seed, std::string_view component) {
  std::uint64_t state = seed ^ StableHash(component);
  return SplitMix64(&state);
}

Rng::Rng(std::uint64_t seed) {
  std::uint64_t state = seed;
  for (auto& s : s_) s = SplitMix64(&state);
}

std::uint64_t Rng::NextU64() { return Step(s_); }

double Rng::Uniform() { return UnitFrom(s_); }

double Rng::Uniform(double lo, double hi) { return UniformFrom(s_, lo, hi); }

std::uint64_t Rng::UniformIndex(std::uint64_t n) {
  NBV_CHECK(n > 0);
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t x = NextU64();
  while (x >= limit) x = NextU64();
  return x % n;
}

// The polar method lives in NormalParts; one draw is a block of one.
double Rng::Normal(double mean, double stddev) {
  double a, b;
  NormalParts(1, &a, &b);
  return mean + stddev * a * b;
}

void Rng::NormalParts(size_t n, double* a, double* b) {
  size_t i = 0;
  if (n > 0 && has_spare_normal_) {
    // Normal() returns mean + stddev * spare; times 1.0 is exact.
    has_spare_normal_ = false;
    a[0] = spare_normal_;
    b[0] = 1.0;
    i = 1;
  }
  // Marsaglia's polar method. The accepted pairs in order: u into a, v into the next a (or v_last
  // for a pair whose second draw is left spare), s into b for now. The generator's state is in
  // locals for the loop: the stores into a and b would otherwise keep it in memory.
  const size_t first_pair = i;
  double v_last = 0.0;
  std::uint64_t state[4] = {s_[0], s_[1], s_[2], s_[3]};
  for (; i < n; i += 2) {
    double u, v, s;
    do {
      u = UniformFrom(state, -1.0, 1.0);
      v = UniformFrom(state, -1.0, 1.0);
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    a[i] = u;
    b[i] = s;
    if (i + 1 < n) {
      a[i + 1] = v;
    } else {
      v_last = v;
    }
  }
  for (int k = 0; k < 4; ++k) s_[k] = state[k];
  // The first draw of a pair is mean + stddev * u * factor, the second mean + stddev * (v *
  // factor), which is what Normal() returns from its spare.
  for (size_t j = first_pair; j < n; j += 2) {
    const double s = b[j];
    const double factor = std::sqrt(-2.0 * std::log(s) / s);
    b[j] = factor;
    if (j + 1 < n) {
      a[j + 1] = a[j + 1] * factor;
      b[j + 1] = 1.0;
    } else {
      spare_normal_ = v_last * factor;
      has_spare_normal_ = true;
    }
  }
}

bool Rng::Bernoulli(double p) { return Uniform() < p; }

}  // namespace nbv
