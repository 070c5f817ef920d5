#pragma once

#include <cstdint>
#include <vector>

namespace nbv {

// Sorts `words` stably by the 48-bit field at bits [first_bit, first_bit + 48): an LSD radix sort
// in four passes of 12 bits (a pass whose digit every word shares is skipped), linear in the number
// of words. `scratch` is working memory (resized as needed; pass the same one again to reuse its
// allocation). first_bit + 48 <= 64.
void RadixSort48(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch,
                 int first_bit);

// The indices 0 .. keys.size() - 1 ordered stably by their keys (keys < 2^48): what
// std::stable_sort of the indices by key gives, by the same four 12-bit passes (a pass whose digit
// every key shares is skipped). Fewer than 2^32 keys.
std::vector<std::uint32_t> RadixOrder48(const std::vector<std::uint64_t>& keys);

}  // namespace nbv
