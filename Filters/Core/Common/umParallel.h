// Deterministic parallel loops on std::thread.
//
// Work is cut into chunks whose boundaries depend only on the range and the grain, never on the
// number of threads, so per-chunk partial results combined in chunk order give bit-identical
// results whatever the thread count (users' regression image tests rely on it).
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace um
{
/// Number of worker threads used by parallelFor; 0 means std::thread::hardware_concurrency().
inline int& defaultThreadCount()
{
  static int n = 0;
  return n;
}

inline int resolveThreads(int requested)
{
  int n = requested > 0 ? requested : defaultThreadCount();
  if (n <= 0)
  {
    n = static_cast<int>(std::thread::hardware_concurrency());
  }
  return std::max(1, n);
}

/// Number of fixed-size chunks [0,n) is cut into with the given grain.
inline std::size_t chunkCount(std::size_t n, std::size_t grain)
{
  grain = std::max<std::size_t>(1, grain);
  return (n + grain - 1) / grain;
}

/// Calls fn(chunkIndex, begin, end) for every chunk of [0,n) of size `grain` (last one shorter),
/// spread over `threads` threads (0: default). Exceptions thrown by fn are rethrown (the first).
template <class Fn>
void parallelChunks(std::size_t n, std::size_t grain, Fn&& fn, int threads = 0)
{
  grain = std::max<std::size_t>(1, grain);
  const std::size_t chunks = chunkCount(n, grain);
  if (chunks == 0)
  {
    return;
  }
  const int nt = static_cast<int>(std::min<std::size_t>(resolveThreads(threads), chunks));
  if (nt == 1)
  {
    for (std::size_t c = 0; c < chunks; ++c)
    {
      fn(c, c * grain, std::min(n, (c + 1) * grain));
    }
    return;
  }
  std::atomic<std::size_t> next{ 0 };
  std::exception_ptr error;
  std::mutex errorMutex;
  auto worker = [&]()
  {
    for (;;)
    {
      const std::size_t c = next.fetch_add(1);
      if (c >= chunks)
      {
        return;
      }
      try
      {
        fn(c, c * grain, std::min(n, (c + 1) * grain));
      }
      catch (...)
      {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error)
        {
          error = std::current_exception();
        }
        next.store(chunks); // stop handing out work
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(nt - 1);
  for (int t = 1; t < nt; ++t)
  {
    pool.emplace_back(worker);
  }
  worker();
  for (std::thread& t : pool)
  {
    t.join();
  }
  if (error)
  {
    std::rethrow_exception(error);
  }
}

/// Calls fn(i) for every i in [0,n).
template <class Fn>
void parallelFor(std::size_t n, Fn&& fn, int threads = 0, std::size_t grain = 1024)
{
  parallelChunks(
    n, grain,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      for (std::size_t i = b; i < e; ++i)
      {
        fn(i);
      }
    },
    threads);
}

/// Deterministic reduction over the fixed chunks of [0,n): partial(b, e) computes the value of
/// the chunk [b, e) (in parallel), then the partials are folded serially in chunk order,
/// acc = combine(acc, partial_c) starting from acc = init. Chunk boundaries and the order of
/// the fold do not depend on the thread count, so floating-point sums are bit-identical for any
/// number of threads (they differ from a plain serial loop, which rounds in another order).
/// @param n        number of indices
/// @param grain    chunk size
/// @param init     start value of the fold (the identity of combine, e.g. 0.0 for a sum)
/// @param partial  T(std::size_t b, std::size_t e)
/// @param combine  T(const T& acc, const T& part)
/// @param threads  worker threads (0: default)
/// @return init for an empty range, else the fold of the chunks' partials
template <class T, class Partial, class Combine>
T parallelReduce(
  std::size_t n, std::size_t grain, T init, Partial&& partial, Combine&& combine, int threads = 0)
{
  std::vector<T> part(chunkCount(n, grain), init);
  parallelChunks(
    n, grain, [&](std::size_t chunk, std::size_t b, std::size_t e) { part[chunk] = partial(b, e); },
    threads);
  T acc = init;
  for (const T& p : part)
  {
    acc = combine(acc, p);
  }
  return acc;
}

/// Stable parallel compaction over fixed chunks of [0,n), in two passes: count(b, e) returns
/// how many items the chunk [b, e) emits (and may compute what they hold), then write(b, e, o)
/// emits them from position o, where o is the total of the chunks before. The positions do not
/// depend on the thread count.
/// @param n       number of indices
/// @param grain   chunk size
/// @param count   std::size_t(std::size_t b, std::size_t e)
/// @param write   void(std::size_t b, std::size_t e, std::size_t first)
/// @param resize  void(std::size_t total), called between the passes (e.g. to size the output)
/// @param threads worker threads (0: default)
/// @return the total number of items
template <class Count, class Resize, class Write>
std::size_t parallelPack(
  std::size_t n, std::size_t grain, Count&& count, Resize&& resize, Write&& write, int threads = 0)
{
  std::vector<std::size_t> offset(chunkCount(n, grain) + 1, 0);
  parallelChunks(
    n, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e) { offset[chunk + 1] = count(b, e); },
    threads);
  for (std::size_t c = 1; c < offset.size(); ++c)
  {
    offset[c] += offset[c - 1];
  }
  resize(offset.back());
  parallelChunks(
    n, grain, [&](std::size_t chunk, std::size_t b, std::size_t e) { write(b, e, offset[chunk]); },
    threads);
  return offset.back();
}

/// The indices i in [0, n) with keep(i), in increasing order, into out (resized to their
/// number): parallelPack() over fixed chunks, so the list does not depend on the thread count.
/// @param n       number of indices
/// @param grain   chunk size
/// @param keep    bool(std::size_t i)
/// @param[out] out  a vector of an integer type (std::vector or ScratchVec)
/// @param threads worker threads (0: default)
template <class Keep, class Vec>
void packIndices(std::size_t n, std::size_t grain, Keep&& keep, Vec& out, int threads = 0)
{
  using Index = typename Vec::value_type;
  parallelPack(
    n, grain,
    [&](std::size_t b, std::size_t e)
    {
      std::size_t cnt = 0;
      for (std::size_t i = b; i < e; ++i)
      {
        cnt += keep(i) ? 1 : 0;
      }
      return cnt;
    },
    [&](std::size_t total) { out.resize(total); },
    [&](std::size_t b, std::size_t e, std::size_t o)
    {
      for (std::size_t i = b; i < e; ++i)
      {
        if (keep(i))
        {
          out[o++] = static_cast<Index>(i);
        }
      }
    },
    threads);
}
} // namespace um
