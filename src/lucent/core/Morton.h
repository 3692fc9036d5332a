#pragma once
// Morton (Z-order) codes: interleaving the bits of three cell coordinates keeps points
// that are close in space close in the sorted order, which is what makes neighbour
// searches and splat rasterisation cache-friendly.
#include <cstdint>

namespace lucent {

// Spreads the low 21 bits of v so that bit i lands on bit 3i.
constexpr std::uint64_t SpreadBits3(std::uint64_t v) {
    v &= 0x1fffff;
    v = (v | v << 32) & 0x1f00000000ffffull;
    v = (v | v << 16) & 0x1f0000ff0000ffull;
    v = (v | v << 8) & 0x100f00f00f00f00full;
    v = (v | v << 4) & 0x10c30c30c30c30c3ull;
    v = (v | v << 2) & 0x1249249249249249ull;
    return v;
}

// The inverse of SpreadBits3: gathers bits 0, 3, 6, ... into the low 21 bits.
constexpr std::uint64_t CompactBits3(std::uint64_t v) {
    v &= 0x1249249249249249ull;
    v = (v ^ (v >> 2)) & 0x10c30c30c30c30c3ull;
    v = (v ^ (v >> 4)) & 0x100f00f00f00f00full;
    v = (v ^ (v >> 8)) & 0x1f0000ff0000ffull;
    v = (v ^ (v >> 16)) & 0x1f00000000ffffull;
    v = (v ^ (v >> 32)) & 0x1fffffull;
    return v;
}

// 63-bit code of a cell with coordinates below 2^21 each.
constexpr std::uint64_t MortonCode3(std::uint64_t x, std::uint64_t y, std::uint64_t z) {
    return SpreadBits3(x) | SpreadBits3(y) << 1 | SpreadBits3(z) << 2;
}

static_assert(MortonCode3(1, 0, 0) == 1 && MortonCode3(0, 1, 0) == 2 && MortonCode3(0, 0, 1) == 4);
static_assert(CompactBits3(SpreadBits3(0x1ABCDE)) == 0x1ABCDE);

}  // namespace lucent
