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
  auto worker = [&]() {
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
    [&](std::size_t, std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
      {
        fn(i);
      }
    },
    threads);
}
} // namespace um
