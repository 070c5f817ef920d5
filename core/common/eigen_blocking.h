#pragma once

#include <cstddef>

namespace nbv {

// Cache sizes in bytes, as Eigen's setCpuCacheSizes takes them.
struct EigenCacheSizes {
  std::ptrdiff_t l1 = 0;
  std::ptrdiff_t l2 = 0;
  std::ptrdiff_t l3 = 0;
};

// 32 KiB, 512 KiB and 32 MiB: the caches of the machine that made the committed runs before the
// pin existed, so that their results still hold.
inline constexpr EigenCacheSizes kPinnedEigenCaches{32 * 1024, 512 * 1024, 32 * 1024 * 1024};

// Eigen splits its large matrix products into blocks sized from the CPU's caches, which it reads
// with cpuid at the first such product, and the blocks decide the order in which each entry's
// terms are summed. Left alone, results would depend on the machine: the same build fitted the
// same superellipsoid to the same points with different last bits on a CPU with 512 KiB of L2
// cache and on one with 1 MiB, and the trials went apart from there. PinEigenBlocking makes
// Eigen plan with fixed sizes (kPinnedEigenCaches) on every machine. nbvsc's command line
// (RunCli) calls it before anything else; a program of its own that runs trials through the
// library calls it first too. Calling it again is harmless. It sets Eigen's process-wide sizes
// and is not thread-safe.
void PinEigenBlocking();

// The sizes Eigen plans its products with now.
EigenCacheSizes EigenCacheSizesInUse();

}  // namespace nbv
