#include "core/common/radix_sort.h"

#include <algorithm>
#include <cstddef>
#include <utility>

#include "core/common/check.h"

namespace nbv {
namespace {

constexpr int kDigitBits = 12;
constexpr std::uint64_t kDigitMask = (std::uint64_t{1} << kDigitBits) - 1;

// The four stable 12-bit passes of an LSD radix sort: *items ordered by digit(item, pass) for
// pass 0 .. 3 in turn, the lowest digit first. A pass whose digit every item shares would leave
// the order as it is and is skipped. *next is working memory of items->size().
template <typename T, typename Digit>
void RadixPasses(std::vector<T>* items, std::vector<T>* next, Digit digit) {
  constexpr size_t kBuckets = size_t{1} << kDigitBits;
  const size_t n = items->size();
  if (n == 0) return;
  std::vector<size_t> counts(kBuckets);
  for (int pass = 0; pass < 4; ++pass) {
    std::fill(counts.begin(), counts.end(), 0);
    for (const T& item : *items) ++counts[digit(item, pass)];
    if (counts[digit(items->front(), pass)] == n) continue;
    size_t sum = 0;
    for (size_t& c : counts) sum += std::exchange(c, sum);
    for (const T& item : *items) (*next)[counts[digit(item, pass)]++] = item;
    items->swap(*next);
  }
}

}  // namespace

void RadixSort48(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch,
                 int first_bit) {
  NBV_CHECK(first_bit >= 0 && first_bit + 48 <= 64);
  scratch->resize(words->size());
  RadixPasses(words, scratch, [first_bit](std::uint64_t w, int pass) {
    return (w >> (first_bit + pass * kDigitBits)) & kDigitMask;
  });
}

std::vector<std::uint32_t> RadixOrder48(const std::vector<std::uint64_t>& keys) {
  NBV_CHECK(keys.size() < (std::uint64_t{1} << 32));
  const size_t n = keys.size();
  std::vector<std::uint32_t> order(n), next(n);
  for (size_t i = 0; i < n; ++i) {
    NBV_CHECK(keys[i] >> 48 == 0);
    order[i] = static_cast<std::uint32_t>(i);
  }
  RadixPasses(&order, &next, [&keys](std::uint32_t i, int pass) {
    return (keys[i] >> (pass * kDigitBits)) & kDigitMask;
  });
  return order;
}

}  // namespace nbv
