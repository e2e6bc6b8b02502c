// Morton (Z-order) codes of 3D integer coordinates of up to 21 bits each.
#pragma once

#include <cstdint>

namespace um
{
/// Spreads the low 21 bits of x to every third bit (bit i goes to bit 3i).
inline std::uint64_t spreadBits3(std::uint64_t x)
{
  x &= 0x1fffffULL;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// Inverse of spreadBits3: gathers every third bit of x (bits 0, 3, 6, ...) into the low 21.
inline std::uint64_t compactBits3(std::uint64_t x)
{
  x &= 0x1249249249249249ULL;
  x = (x ^ (x >> 2)) & 0x10c30c30c30c30c3ULL;
  x = (x ^ (x >> 4)) & 0x100f00f00f00f00fULL;
  x = (x ^ (x >> 8)) & 0x1f0000ff0000ffULL;
  x = (x ^ (x >> 16)) & 0x1f00000000ffffULL;
  x = (x ^ (x >> 32)) & 0x1fffffULL;
  return x;
}
} // namespace um
