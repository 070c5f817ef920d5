#include "core/mapping/internal/morton.h"

#include "core/common/radix_sort.h"

namespace nbv::mapping::internal {

void RadixSortByMorton(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch) {
  RadixSort48(words, scratch, kKindBits);
}

}  // namespace nbv::mapping::internal
