#pragma once

// Morton codes of keys and the update words of an insertion (a cell's code and what the insertion
// does to it), sorted by code so that the octree is updated in one pass. For core/mapping only.

#include <cstdint>
#include <vector>

#include "core/mapping/internal/keys.h"
#include "core/mapping/occupancy_map.h"

namespace nbv::mapping::internal {

// 48-bit Morton code of a key: bits 3i, 3i + 1, 3i + 2 hold bit i of x, y, z, so the three bits of
// level i are OctoMap's child index at that level (x -> 1, y -> 2, z -> 4) and sorting by the code
// lists cells in octree order.
constexpr std::uint64_t Spread3Bits(std::uint64_t v) {
  v &= 0xffff;
  v = (v | (v << 16)) & 0x0000ff0000ffull;
  v = (v | (v << 8)) & 0x00f00f00f00full;
  v = (v | (v << 4)) & 0x0c30c30c30c3ull;
  v = (v | (v << 2)) & 0x249249249249ull;
  return v;
}

// Spread3Bits of every byte.
struct Spread3Table {
  std::uint32_t of_byte[256];
};
constexpr Spread3Table MakeSpread3Table() {
  Spread3Table table{};
  for (int b = 0; b < 256; ++b) table.of_byte[b] = static_cast<std::uint32_t>(Spread3Bits(b));
  return table;
}
inline constexpr Spread3Table kSpread3Table = MakeSpread3Table();

// Spread3Bits of the low 16 bits, a byte at a time from the table: fewer instructions than the
// shifts and masks (the insertion makes an update word of every cell it updates).
constexpr std::uint64_t Spread3(std::uint64_t v) {
  return std::uint64_t{kSpread3Table.of_byte[v & 0xff]} |
         std::uint64_t{kSpread3Table.of_byte[(v >> 8) & 0xff]} << 24;
}

// The inverse of Spread3.
inline std::uint16_t Compact3(std::uint64_t v) {
  v &= 0x249249249249ull;
  v = (v | (v >> 2)) & 0x0c30c30c30c3ull;
  v = (v | (v >> 4)) & 0x00f00f00f00full;
  v = (v | (v >> 8)) & 0x0000ff0000ffull;
  v = (v | (v >> 16)) & 0xffffull;
  return static_cast<std::uint16_t>(v);
}

inline std::uint64_t Morton(std::uint16_t x, std::uint16_t y, std::uint16_t z) {
  return Spread3(x) | (Spread3(y) << 1) | (Spread3(z) << 2);
}
inline std::uint64_t Morton(const OcTreeKey& k) { return Morton(k[0], k[1], k[2]); }
inline std::uint64_t Morton(const CellKey& k) { return Morton(k.x, k.y, k.z); }

// What an insertion does to one cell, stored in the two low bits of an update word (the Morton
// code of the cell above them).
enum UpdateKind : std::uint64_t { kMiss = 0, kHitOther = 1, kHitFruit = 2 };
constexpr int kKindBits = 2;
inline UpdateKind KindOf(std::uint64_t update) { return static_cast<UpdateKind>(update & 3); }

// Sorts update words by their Morton code (bits 2..49): LSD radix sort, 4 passes of 12 bits.
void RadixSortByMorton(std::vector<std::uint64_t>* words, std::vector<std::uint64_t>* scratch);

}  // namespace nbv::mapping::internal
