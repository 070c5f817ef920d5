#pragma once

#include <cstdint>
#include <vector>

namespace nbv {

// Sorts `words` stably by the 48-bit field at bits [first_bit, first_bit + 48): an LSD radix sort
// in four passes of 12 bits, linear in the number of words. `scratch` is working memory (resized
// as needed; pass the same one again to reuse its allocation). first_bit + 48 <= 64.
void RadixSort48(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch,
                 int first_bit);

}  // namespace nbv
