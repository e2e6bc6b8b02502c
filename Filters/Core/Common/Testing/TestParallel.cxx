#include "umParallel.h"

#include <gtest/gtest.h>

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
  auto sum = [&](int threads) {
    const std::size_t grain = 1000;
    std::vector<double> partial(um::chunkCount(n, grain), 0.0);
    um::parallelChunks(
      n, grain,
      [&](std::size_t c, std::size_t b, std::size_t e) {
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
                 [](std::size_t i) {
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
  um::parallelFor(0, [&](std::size_t) { ++calls; }, 2);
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
