// Stable LSD radix sort by 64-bit keys: Morton orders of points and triangles sort with it.
#pragma once

#include <cstdint>
#include <vector>

namespace um
{
/// Sorts `payload` (and `key` with it) by ascending key, 16 bits a pass for `passes` passes
/// (3 for 48-bit keys, 4 for 64). Stable: equal keys keep their order, so the result is
/// deterministic.
/// @param[in,out] key      one key per element
/// @param[in,out] payload  same size as key
/// @param passes           number of 16-bit digits to sort by, 1..4
template <class T>
void radixSortByKey(std::vector<std::uint64_t>& key, std::vector<T>& payload, int passes)
{
  const std::size_t n = key.size();
  std::vector<std::uint64_t> key2(n);
  std::vector<T> payload2(n);
  std::vector<std::uint32_t> count(1u << 16);
  for (int pass = 0; pass < passes; ++pass)
  {
    const int shift = 16 * pass;
    std::fill(count.begin(), count.end(), 0u);
    for (std::size_t i = 0; i < n; ++i)
    {
      ++count[(key[i] >> shift) & 0xFFFF];
    }
    std::uint32_t sum = 0;
    for (std::uint32_t& c : count)
    {
      const std::uint32_t t = c;
      c = sum;
      sum += t;
    }
    for (std::size_t i = 0; i < n; ++i)
    {
      const std::uint32_t dst = count[(key[i] >> shift) & 0xFFFF]++;
      key2[dst] = key[i];
      payload2[dst] = payload[i];
    }
    key.swap(key2);
    payload.swap(payload2);
  }
}
} // namespace um
