// Radix sorts against std::stable_sort: keys only, by the high bits only, with a payload;
// small (comparison sort) and large (radix) inputs; any thread count gives the same result.
#include "umRadixSort.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace
{
std::vector<std::uint64_t> randomKeys(std::size_t n, int bits, unsigned seed)
{
  std::mt19937_64 rng(seed);
  std::vector<std::uint64_t> k(n);
  const std::uint64_t mask = bits >= 64 ? ~std::uint64_t(0) : (std::uint64_t(1) << bits) - 1;
  for (auto& x : k)
    x = rng() & mask;
  return k;
}
} // namespace

TEST(RadixSort, KeysMatchStdSort)
{
  for (std::size_t n : { 0u, 1u, 1000u, 300000u })
    for (int bits : { 20, 48, 64 })
      for (int threads : { 1, 2, 3 })
      {
        SCOPED_TRACE(std::to_string(n) + " keys, " + std::to_string(bits) + " bits, " +
          std::to_string(threads) + " threads");
        std::vector<std::uint64_t> k = randomKeys(n, bits, 7);
        std::vector<std::uint64_t> ref = k;
        std::sort(ref.begin(), ref.end());
        um::radixSort(k, threads);
        EXPECT_EQ(k, ref);
      }
}

TEST(RadixSort, HighBitsOnlyIsStable)
{
  // (group << 32 | index): sorting by bit 32 and up must keep the indices of a group in order,
  // even where the low halves are not increasing.
  for (std::size_t n : { 3000u, 200000u })
    for (int threads : { 1, 2 })
    {
      std::vector<std::uint64_t> k = randomKeys(n, 52, 11);
      std::vector<std::uint64_t> ref = k;
      std::stable_sort(ref.begin(), ref.end(),
        [](std::uint64_t a, std::uint64_t b) { return (a >> 32) < (b >> 32); });
      um::radixSort(k, threads, 32);
      EXPECT_EQ(k, ref) << n << " keys, " << threads << " threads";
    }
}

TEST(RadixSort, PayloadFollowsKeysStably)
{
  for (std::size_t n : { 500u, 250000u })
    for (int threads : { 1, 2, 4 })
    {
      // few distinct keys: many ties, which must keep the input order
      std::vector<std::uint64_t> k = randomKeys(n, 10, 3);
      for (auto& x : k)
        x <<= 50;
      std::vector<std::int32_t> p(n);
      for (std::size_t i = 0; i < n; ++i)
        p[i] = static_cast<std::int32_t>(i);
      std::vector<std::pair<std::uint64_t, std::int32_t>> ref(n);
      for (std::size_t i = 0; i < n; ++i)
        ref[i] = { k[i], p[i] };
      std::stable_sort(
        ref.begin(), ref.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
      um::radixSortByKey(k, p, threads);
      for (std::size_t i = 0; i < n; ++i)
      {
        ASSERT_EQ(k[i], ref[i].first) << i;
        ASSERT_EQ(p[i], ref[i].second) << i;
      }
    }
}
