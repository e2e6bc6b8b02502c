// Morton keys of octree cells and nodes, and the hash indices from keys to array positions.
// Internal to um_poisson.
#pragma once

#include "umMorton.h"
#include "umParallel.h"
#include "umScratchVector.h"

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace um
{
namespace detail
{
namespace poisson
{
using u64 = std::uint64_t;
using I3 = std::array<int, 3>;

inline u64 morton(const I3& c)
{
  return spreadBits3(static_cast<u64>(c[0])) | (spreadBits3(static_cast<u64>(c[1])) << 1) |
    (spreadBits3(static_cast<u64>(c[2])) << 2);
}
inline I3 demorton(u64 m)
{
  return { static_cast<int>(compactBits3(m)), static_cast<int>(compactBits3(m >> 1)),
    static_cast<int>(compactBits3(m >> 2)) };
}

/// Open-addressing map from unique 64-bit keys to their position in a key array.
class KeyIndex
{
public:
  void build(const std::vector<u64>& keys)
  {
    int bits = 4;
    while ((std::size_t(1) << bits) < keys.size() * 2 + 16)
    {
      ++bits;
    }
    Shift = 64 - bits;
    Mask = (u64(1) << bits) - 1;
    // Keys is only read where Vals marks a used slot: no need to zero it
    Keys.clear();
    Keys.resize(std::size_t(1) << bits);
    Vals.assign(std::size_t(1) << bits, -1);
    for (std::size_t i = 0; i < keys.size(); ++i)
    {
      u64 s = slot(keys[i]);
      while (Vals[s] >= 0)
      {
        s = (s + 1) & Mask;
      }
      Keys[s] = keys[i];
      Vals[s] = static_cast<std::int32_t>(i);
    }
  }
  std::int32_t find(u64 key) const
  {
    u64 s = slot(key);
    for (;;)
    {
      const std::int32_t v = Vals[s];
      if (v < 0)
      {
        return -1;
      }
      if (Keys[s] == key)
      {
        return v;
      }
      s = (s + 1) & Mask;
    }
  }
  std::size_t bytes() const { return Keys.capacity() * 8 + Vals.capacity() * 4; }

private:
  u64 slot(u64 k) const { return (k * 0x9E3779B97F4A7C15ULL) >> Shift; }
  ScratchVec<u64> Keys;
  std::vector<std::int32_t> Vals;
  int Shift = 60;
  u64 Mask = 15;
};

/// Map from Morton keys to indices: a hash of aligned 8x8x8 bricks, each a dense array of 512
/// indices. Neighbouring keys mostly share a brick, so lookups stay in cache.
class BrickIndex
{
public:
  /// @param keys Morton keys (any order), value = position in the array
  void build(const std::vector<u64>& keys, int threads)
  {
    std::vector<u64> bricks;
    bricks.reserve(keys.size() / 64 + 1);
    for (u64 k : keys)
    {
      if (bricks.empty() || bricks.back() != (k >> 9))
      {
        bricks.push_back(k >> 9);
      }
    }
    std::sort(bricks.begin(), bricks.end());
    bricks.erase(std::unique(bricks.begin(), bricks.end()), bricks.end());
    Bricks.build(bricks);
    Dense.assign(bricks.size() * 512, -1);
    // keys are unique, so every key has its own slot: a race-free parallel fill
    parallelFor(
      keys.size(),
      [&](std::size_t i)
      {
        const std::int32_t b = Bricks.find(keys[i] >> 9);
        Dense[std::size_t(b) * 512 + (keys[i] & 511)] = static_cast<std::int32_t>(i);
      },
      threads, 8192);
  }
  std::int32_t find(u64 key) const
  {
    const std::int32_t b = Bricks.find(key >> 9);
    return b < 0 ? -1 : Dense[std::size_t(b) * 512 + (key & 511)];
  }

  std::size_t bytes() const { return Dense.capacity() * 4 + Bricks.bytes(); }

  /// Two-step lookup for many keys of the same few bricks: brick(key >> 9) once, then
  /// inBrick(b, key) for each key of that brick (b >= 0).
  std::int32_t brick(u64 brickKey) const { return Bricks.find(brickKey); }
  std::int32_t inBrick(std::int32_t b, u64 key) const
  {
    return Dense[std::size_t(b) * 512 + (key & 511)];
  }

private:
  KeyIndex Bricks;
  std::vector<std::int32_t> Dense;
};
} // namespace poisson
} // namespace detail
} // namespace um
