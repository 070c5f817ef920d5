#include "core/mapping/internal/morton.h"

#include "core/common/radix_sort.h"

namespace nbv::mapping::internal {

namespace {

// The table spreads every 16-bit value as the shifts and masks do: checked when this file compiles.
constexpr bool Spread3TableIsSpread3Bits() {
  for (std::uint64_t v = 0; v <= 0xffff; ++v) {
    if (Spread3(v) != Spread3Bits(v)) return false;
  }
  return true;
}
static_assert(Spread3TableIsSpread3Bits(), "Spread3 must give Spread3Bits for every 16-bit value");

}  // namespace

void RadixSortByMorton(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch) {
  RadixSort48(words, scratch, kKindBits);
}

}  // namespace nbv::mapping::internal
