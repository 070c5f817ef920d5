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

std::vector<std::uint32_t> RadixOrder48(const std::vector<std::uint64_t>& keys) {
  NBV_CHECK(keys.size() < (std::uint64_t{1} << 32));
  constexpr int kDigitBits = 12;
  constexpr std::uint64_t kDigit = (std::uint64_t{1} << kDigitBits) - 1;
  const size_t n = keys.size();
  std::vector<std::uint32_t> order(n), next(n);
  for (size_t i = 0; i < n; ++i) {
    NBV_CHECK(keys[i] >> 48 == 0);
    order[i] = static_cast<std::uint32_t>(i);
  }
  if (n == 0) return order;
  std::vector<std::uint32_t> counts(size_t{1} << kDigitBits);
  for (int pass = 0; pass < 4; ++pass) {
    const int shift = pass * kDigitBits;
    std::fill(counts.begin(), counts.end(), 0);
    for (const std::uint32_t i : order) ++counts[keys[i] >> shift & kDigit];
    if (counts[keys[order[0]] >> shift & kDigit] == n) continue;  // one digit: the order stays
    std::uint32_t sum = 0;
    for (std::uint32_t& c : counts) sum += std::exchange(c, sum);
    for (const std::uint32_t i : order) next[counts[keys[i] >> shift & kDigit]++] = i;
    order.swap(next);
  }
  return order;
}

}  // namespace nbv
