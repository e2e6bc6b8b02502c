// Stable LSD radix sorts of 64-bit keys (Morton orders of points, triangles and octree nodes).
#pragma once

#include "umParallel.h"
#include "umScratchVector.h"

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

namespace um
{
namespace detail
{
/// Sorts key[0,n) (and pay[0,n) with it when pay is not null) by the bits [firstBit, 64) of the
/// keys, 16 bits a pass. A pass is skipped when no key has a digit there (all higher bits zero)
/// or every key has the same digit. Each pass cuts the input into fixed chunks: per-chunk digit
/// histograms, then every chunk scatters from its own offsets (digit-major, chunk order), which
/// keeps each pass stable. A stable sort has one result, so it does not depend on the chunks
/// or on the thread count.
template <class T>
void radixSortImpl(std::uint64_t* key, T* pay, std::size_t n, int firstBit, int threads)
{
  if (n < 2)
  {
    return;
  }
  const auto below = [firstBit](std::uint64_t a, std::uint64_t b)
  { return (a >> firstBit) < (b >> firstBit); };
  if (n < 4096)
  {
    // a 16-bit pass clears and scans a 256 KB histogram: a comparison sort is cheaper here
    if (!pay)
    {
      std::stable_sort(key, key + n, below);
      return;
    }
    std::vector<std::pair<std::uint64_t, T>> kp(n);
    for (std::size_t i = 0; i < n; ++i)
    {
      kp[i] = { key[i], pay[i] };
    }
    std::stable_sort(
      kp.begin(), kp.end(), [&](const auto& a, const auto& b) { return below(a.first, b.first); });
    for (std::size_t i = 0; i < n; ++i)
    {
      key[i] = kp[i].first;
      pay[i] = kp[i].second;
    }
    return;
  }
  std::uint64_t maxKey = 0;
  for (std::size_t i = 0; i < n; ++i)
  {
    maxKey = std::max(maxKey, key[i]);
  }
  // at most one chunk per 65536 keys: each chunk has a 256 KB histogram to clear and scan
  const std::size_t nChunks = std::min<std::size_t>(
    static_cast<std::size_t>(resolveThreads(threads)), std::max<std::size_t>(1, n >> 16));
  const std::size_t grain = (n + nChunks - 1) / nChunks;
  const std::size_t chunks = chunkCount(n, grain);
  constexpr int kBits = 16; // 16 beat 11 and 8 on the 742k- and 1.485M-key sorts of the decimator
  constexpr std::size_t kDigits = std::size_t(1) << kBits;
  constexpr std::uint64_t kMask = kDigits - 1;
  ScratchVec<std::uint64_t> keyTmp(n);
  ScratchVec<T> payTmp(pay ? n : 0);
  std::vector<std::uint32_t> count(chunks * kDigits);
  std::uint64_t* ks = key;
  std::uint64_t* kd = keyTmp.data();
  T* ps = pay;
  T* pd = pay ? payTmp.data() : nullptr;
  for (int shift = firstBit; shift < 64 && (maxKey >> shift) != 0; shift += kBits)
  {
    parallelChunks(
      n, grain,
      [&](std::size_t c, std::size_t b, std::size_t e)
      {
        std::uint32_t* cnt = &count[c * kDigits];
        std::fill(cnt, cnt + kDigits, 0u);
        for (std::size_t i = b; i < e; ++i)
        {
          ++cnt[(ks[i] >> shift) & kMask];
        }
      },
      threads);
    std::uint32_t sum = 0;
    bool uniform = false;
    for (std::size_t d = 0; d < kDigits; ++d)
    {
      std::uint32_t digitTotal = 0;
      for (std::size_t c = 0; c < chunks; ++c)
      {
        std::uint32_t& x = count[c * kDigits + d];
        const std::uint32_t t = x;
        x = sum;
        sum += t;
        digitTotal += t;
      }
      uniform = uniform || digitTotal == n;
    }
    if (uniform)
    {
      continue; // every key has this digit: the pass would not move anything
    }
    parallelChunks(
      n, grain,
      [&](std::size_t c, std::size_t b, std::size_t e)
      {
        std::uint32_t* cnt = &count[c * kDigits];
        for (std::size_t i = b; i < e; ++i)
        {
          const std::uint32_t dst = cnt[(ks[i] >> shift) & kMask]++;
          kd[dst] = ks[i];
          if (pay)
          {
            pd[dst] = ps[i];
          }
        }
      },
      threads);
    std::swap(ks, kd);
    std::swap(ps, pd);
  }
  if (ks != key)
  {
    // odd number of scatter passes: the result is in the scratch buffers
    std::copy(ks, ks + n, key);
    if (pay)
    {
      std::copy(ps, ps + n, pay);
    }
  }
}
} // namespace detail

/// Sorts 64-bit keys in ascending order, by the bits [firstBit, 64) only: with firstBit > 0,
/// keys equal in those bits keep their order (stable), so low bits can carry a payload that is
/// already in order, e.g. (vertex << 32 | index) sorts indices by vertex.
/// @param[in,out] keys  a std::vector or ScratchVec of std::uint64_t
/// @param threads       worker threads (0: default); the result does not depend on it
/// @param firstBit      lowest key bit sorted by, a multiple of 16 below 64
template <class KeyVec>
void radixSort(KeyVec& keys, int threads, int firstBit = 0)
{
  detail::radixSortImpl<char>(keys.data(), nullptr, keys.size(), firstBit, threads);
}

/// Sorts `payload` (and `key` with it) by ascending key. Stable: equal keys keep their order,
/// so the result is deterministic (and independent of the thread count).
/// @param[in,out] key      one std::uint64_t key per element (std::vector or ScratchVec)
/// @param[in,out] payload  same size as key (std::vector or ScratchVec)
/// @param threads          worker threads (0: default)
template <class KeyVec, class PayVec>
void radixSortByKey(KeyVec& key, PayVec& payload, int threads = 1)
{
  detail::radixSortImpl(key.data(), payload.data(), key.size(), 0, threads);
}
} // namespace um
