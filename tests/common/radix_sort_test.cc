#include "core/common/radix_sort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "core/common/rng.h"

namespace nbv {
namespace {

constexpr std::uint64_t kField = (std::uint64_t{1} << 48) - 1;

// Random words with few distinct fields (ties, to see stability) and random bits outside them.
std::vector<std::uint64_t> RandomWords(int first_bit, size_t n) {
  Rng rng(7);
  std::vector<std::uint64_t> words;
  for (size_t i = 0; i < n; ++i) {
    const std::uint64_t field = rng.UniformIndex(300) * 0x9e3779b97f4aull & kField;
    const std::uint64_t other = rng.UniformIndex(1u << 16);
    const std::uint64_t low = first_bit > 0 ? other & ((std::uint64_t{1} << first_bit) - 1) : 0;
    const std::uint64_t high = first_bit + 48 < 64 ? other << (first_bit + 48) : 0;
    words.push_back((field << first_bit) | low | high);
  }
  return words;
}

TEST(RadixSort48Test, SortsStablyByTheFieldAsAComparisonSortDoes) {
  for (const int first_bit : {0, 2, 16}) {
    std::vector<std::uint64_t> words = RandomWords(first_bit, 5000);
    std::vector<std::uint64_t> expected = words;
    std::stable_sort(expected.begin(), expected.end(), [&](std::uint64_t a, std::uint64_t b) {
      return ((a >> first_bit) & kField) < ((b >> first_bit) & kField);
    });
    std::vector<std::uint64_t> scratch;
    RadixSort48(&words, &scratch, first_bit);
    EXPECT_EQ(words, expected) << "field at bit " << first_bit;
  }
}

// Fields whose digits (12 bits each) are partly the same in every word (a sort that skips such
// passes must still give the stable order): the high digits (fields below 2^12), the low digits
// (multiples of 2^24), a middle digit shared by all; and a middle digit shared by all but every
// seventh word.
TEST(RadixSort48Test, DigitsSharedByEveryWordLeaveTheSameOrder) {
  const std::uint64_t shared = 0x5a5ull << 12;  // digit 1 is 0x5a5
  const std::uint64_t shapes[] = {0xfffull, 0xfffull << 24, 0xfff000fffull << 12 | 0xfff};
  for (int c = 0; c < 4; ++c) {
    std::vector<std::uint64_t> words = RandomWords(2, 5000);
    for (size_t i = 0; i < words.size(); ++i) {
      const std::uint64_t w = words[i];
      std::uint64_t field = w >> 2 & kField;
      if (c < 3) {
        field = (field & shapes[c]) | (shared & ~shapes[c] & kField);
      } else {
        field = (field & ~(0xfffull << 12)) | (i % 7 == 0 ? 0x123ull << 12 : shared);
      }
      words[i] = (w & ~(kField << 2)) | field << 2;
    }
    std::vector<std::uint64_t> expected = words;
    std::stable_sort(expected.begin(), expected.end(), [](std::uint64_t a, std::uint64_t b) {
      return ((a >> 2) & kField) < ((b >> 2) & kField);
    });
    std::vector<std::uint64_t> scratch;
    RadixSort48(&words, &scratch, 2);
    EXPECT_EQ(words, expected) << "case " << c;
  }
}

// RadixOrder48 is std::stable_sort of the indices by key: with ties, with keys that share their
// high digits (passes skipped), with keys that use all 48 bits, and with a digit that every key
// but each seventh shares, under a digit with many ties (a pass that must not be skipped).
TEST(RadixOrder48Test, IsTheStableOrderOfTheIndicesByKey) {
  Rng rng(11);
  std::vector<std::vector<std::uint64_t>> cases;
  for (const std::uint64_t range : {std::uint64_t{300}, std::uint64_t{1} << 20, kField + 1}) {
    cases.emplace_back();
    for (int i = 0; i < 4000; ++i) cases.back().push_back(rng.NextU64() % range);
  }
  cases.emplace_back();
  for (int i = 0; i < 4000; ++i) {
    const std::uint64_t digit1 = i % 7 == 3 ? 0x123 : 0x5a5;
    cases.back().push_back(rng.UniformIndex(4) << 24 | digit1 << 12 | rng.UniformIndex(4096));
  }
  for (size_t c = 0; c < cases.size(); ++c) {
    const std::vector<std::uint64_t>& keys = cases[c];
    std::vector<std::uint32_t> expected(keys.size());
    for (size_t i = 0; i < keys.size(); ++i) expected[i] = static_cast<std::uint32_t>(i);
    std::stable_sort(expected.begin(), expected.end(),
                     [&](std::uint32_t a, std::uint32_t b) { return keys[a] < keys[b]; });
    EXPECT_EQ(RadixOrder48(keys), expected) << "case " << c;
  }
  EXPECT_TRUE(RadixOrder48({}).empty());
}

TEST(RadixSort48Test, EmptyAndSingleWordsAreSorted) {
  std::vector<std::uint64_t> empty, scratch;
  RadixSort48(&empty, &scratch, 0);
  EXPECT_TRUE(empty.empty());
  std::vector<std::uint64_t> one = {42};
  RadixSort48(&one, &scratch, 0);
  EXPECT_EQ(one, std::vector<std::uint64_t>{42});
}

}  // namespace
}  // namespace nbv
