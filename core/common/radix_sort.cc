#include "core/common/radix_sort.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include "core/common/check.h"

namespace nbv {

void RadixSort48(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch,
                 int first_bit) {
  NBV_CHECK(first_bit >= 0 && first_bit + 48 <= 64);
  constexpr int kDigitBits = 12;
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  scratch->resize(words->size());
  std::vector<size_t> counts(kBuckets);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = first_bit + pass * kDigitBits;
    std::fill(counts.begin(), counts.end(), 0);
    for (const std::uint64_t w : *words) ++counts[(w >> shift) & (kBuckets - 1)];
    size_t sum = 0;
    for (size_t& c : counts) sum += std::exchange(c, sum);
    for (const std::uint64_t w : *words) (*scratch)[counts[(w >> shift) & (kBuckets - 1)]++] = w;
    words->swap(*scratch);
  }
}

}  // namespace nbv
