#include "umParallel.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <numeric>
#include <stdexcept>

TEST(Parallel, ChunkedSumIsIdenticalForAnyThreadCount)
{
  const std::size_t n = 100003;
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    values[i] = 1.0 / (1.0 + static_cast<double>(i));
  }
  auto sum = [&](int threads)
  {
    const std::size_t grain = 1000;
    std::vector<double> partial(um::chunkCount(n, grain), 0.0);
    um::parallelChunks(
      n, grain,
      [&](std::size_t c, std::size_t b, std::size_t e)
      {
        for (std::size_t i = b; i < e; ++i)
        {
          partial[c] += values[i];
        }
      },
      threads);
    return std::accumulate(partial.begin(), partial.end(), 0.0);
  };
  const double s1 = sum(1);
  EXPECT_EQ(s1, sum(2));
  EXPECT_EQ(s1, sum(7));
  EXPECT_NEAR(s1, 12.0901, 1e-3); // harmonic number H_100003
}

TEST(Parallel, ExceptionsReachTheCaller)
{
  EXPECT_THROW(um::parallelFor(
                 5000,
                 [](std::size_t i)
                 {
                   if (i == 4321)
                   {
                     throw std::runtime_error("boom");
                   }
                 },
                 2, 100),
    std::runtime_error);
}

TEST(Parallel, EmptyRangeCallsNothing)
{
  int calls = 0;
  um::parallelFor(
    0, [&](std::size_t) { ++calls; }, 2);
  EXPECT_EQ(calls, 0);
}

TEST(Parallel, PackKeepsOrderWhateverTheThreads)
{
  // the multiples of 3 or 7 below 100003, packed in chunks of 1000
  const std::size_t n = 100003;
  const auto keep = [](std::size_t i) { return i % 3 == 0 || i % 7 == 0; };
  std::vector<std::size_t> expected;
  for (std::size_t i = 0; i < n; ++i)
  {
    if (keep(i))
    {
      expected.push_back(i);
    }
  }
  for (const int threads : { 1, 2, 7 })
  {
    std::vector<std::size_t> out;
    const std::size_t total = um::parallelPack(
      n, 1000,
      [&](std::size_t b, std::size_t e)
      {
        std::size_t c = 0;
        for (std::size_t i = b; i < e; ++i)
        {
          c += keep(i) ? 1 : 0;
        }
        return c;
      },
      [&](std::size_t t) { out.assign(t, n); },
      [&](std::size_t b, std::size_t e, std::size_t o)
      {
        for (std::size_t i = b; i < e; ++i)
        {
          if (keep(i))
          {
            out[o++] = i;
          }
        }
      },
      threads);
    EXPECT_EQ(total, expected.size());
    EXPECT_EQ(out, expected) << threads << " threads";
    std::vector<std::size_t> indices{ 1, 2, 3 }; // resized and overwritten
    um::packIndices(n, 1000, keep, indices, threads);
    EXPECT_EQ(indices, expected) << "packIndices, " << threads << " threads";
  }
}

TEST(Parallel, ReduceIsBitIdenticalWhateverTheThreads)
{
  // terms of very different magnitude, so that the rounding depends on the order of the adds
  const std::size_t n = 100003;
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i)
  {
    values[i] = (i % 2 ? -1.0 : 1.0) * std::pow(1.37, static_cast<double>(i % 61)) / (1.0 + i);
  }
  const std::size_t grain = 1000;
  auto sum = [&](int threads)
  {
    return um::parallelReduce(
      n, grain, 0.0,
      [&](std::size_t b, std::size_t e)
      {
        double acc = 0;
        for (std::size_t i = b; i < e; ++i)
        {
          acc += values[i];
        }
        return acc;
      },
      std::plus<double>(), threads);
  };
  // the same grouping written out serially: chunk sums, then their sum in chunk order
  double expected = 0;
  for (std::size_t b = 0; b < n; b += grain)
  {
    double acc = 0;
    for (std::size_t i = b; i < std::min(n, b + grain); ++i)
    {
      acc += values[i];
    }
    expected += acc;
  }
  double serial = 0;
  for (double v : values)
  {
    serial += v;
  }
  for (const int threads : { 1, 2, 7 })
  {
    const double s = sum(threads);
    // bit-identical, not merely close: compare the representations
    EXPECT_EQ(std::memcmp(&s, &expected, sizeof s), 0) << threads << " threads: " << s;
  }
  // the test can fail: the data is chosen so that another grouping rounds differently
  EXPECT_NE(expected, serial);
  EXPECT_NEAR(expected, serial, 1e-9 * std::abs(serial) + 1e-12);
}

TEST(Parallel, ReduceFoldsInChunkOrder)
{
  // a non-commutative combine (append the chunk's first index) shows the fold order
  using Firsts = std::vector<std::size_t>;
  for (const int threads : { 1, 2, 7 })
  {
    const Firsts firsts = um::parallelReduce(
      10, 3, Firsts{}, [](std::size_t b, std::size_t) { return Firsts{ b }; },
      [](Firsts acc, const Firsts& p)
      {
        acc.insert(acc.end(), p.begin(), p.end());
        return acc;
      },
      threads);
    EXPECT_EQ(firsts, (Firsts{ 0, 3, 6, 9 })) << threads << " threads";
  }
  // an empty range gives init without calling partial
  int calls = 0;
  const double r = um::parallelReduce(
    0, 8, 42.0,
    [&](std::size_t, std::size_t)
    {
      ++calls;
      return 1.0;
    },
    std::plus<double>(), 2);
  EXPECT_EQ(r, 42.0);
  EXPECT_EQ(calls, 0);
}
