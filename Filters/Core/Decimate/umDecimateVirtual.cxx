// Decimator: Garland-Heckbert virtual pairs (candidates found with a kd-tree, their costs).
// See umDecimator.h.
#include "umDecimator.h"

#include "umKdTree.h"
#include "umParallel.h"
#include "umRadixSort.h"

#include <algorithm>
#include <atomic>
#include <string>
#include <vector>

namespace um
{
namespace detail
{
// Candidate virtual pairs: every pair of working vertices closer than virtualPairDistance that
// shares no edge and is not two locked vertices (those never merge), found with a kd-tree on
// the input positions. Per-chunk results concatenated in chunk order and sorted per vertex: the
// pair set and the entry order do not depend on the thread count.
void Decimator::buildVirtualPairs()
{
  const double t = Opt.virtualPairDistance;
  const double t2 = t * t;
  std::vector<Vec3> pts(NV);
  for (std::size_t v = 0; v < NV; ++v)
  {
    pts[v] = V[v].p;
  }
  const KdTree tree(pts);
  const std::size_t cap = kMaxVirtualPairsPerVertex * NV;
  const std::size_t grain = 2048;
  std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> parts(chunkCount(NV, grain));
  std::atomic<std::size_t> total{ 0 };
  parallelChunks(
    NV, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::uint32_t, double>> found;
      std::vector<std::int32_t> nb;
      auto& out = parts[chunk];
      for (std::size_t vi = b; vi < e; ++vi)
      {
        if (total.load(std::memory_order_relaxed) > cap)
        {
          return; // the total is over the cap whatever the other chunks find: we throw below
        }
        const auto v = static_cast<std::int32_t>(vi);
        tree.radius(V[v].p, t, found, false);
        nb.clear();
        walkConst(v,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            nb.push_back(F[f].v[(k + 1) % 3]);
            nb.push_back(F[f].v[(k + 2) % 3]);
          });
        std::sort(nb.begin(), nb.end());
        const std::size_t before = out.size();
        for (const auto& hit : found)
        {
          const auto x = static_cast<std::int32_t>(hit.first);
          if (x <= v || !(hit.second < t2) || (V[v].flags & V[x].flags & kLocked) ||
            std::binary_search(nb.begin(), nb.end(), x))
          {
            continue;
          }
          out.emplace_back(v, x);
        }
        std::sort(out.begin() + static_cast<std::ptrdiff_t>(before), out.end());
        total.fetch_add(out.size() - before, std::memory_order_relaxed);
      }
    },
    Opt.threads);
  const std::size_t P = total.load();
  if (P > cap || 2 * P >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    std::ostringstream s;
    s << "decimate: virtualPairDistance " << t << " gives more than " << kMaxVirtualPairsPerVertex
      << " candidate pairs per vertex on average (" << NV
      << " vertices), the memory limit: use a smaller distance";
    throw Error(s.str());
  }
  std::vector<std::int32_t> pos(NV + 1, 0);
  for (const auto& part : parts)
  {
    for (const auto& pr : part)
    {
      ++pos[pr.first + 1];
      ++pos[pr.second + 1];
    }
  }
  for (std::size_t v = 0; v < NV; ++v)
  {
    pos[v + 1] += pos[v];
  }
  VHead.assign(NV, -1);
  for (std::size_t v = 0; v < NV; ++v)
  {
    if (pos[v] < pos[v + 1])
    {
      VHead[v] = pos[v];
    }
  }
  VE.resize(2 * P);
  for (auto& part : parts)
  {
    for (const auto& pr : part)
    {
      const std::int32_t ea = pos[pr.first]++, eb = pos[pr.second]++;
      VE[ea] = { pr.second, std::numeric_limits<float>::infinity(), ea + 1, eb };
      VE[eb] = { pr.first, std::numeric_limits<float>::infinity(), eb + 1, ea };
    }
    std::vector<std::pair<std::int32_t, std::int32_t>>().swap(part);
  }
  // pos[v] is now the end of v's range: terminate the lists there.
  for (std::size_t v = 0; v < NV; ++v)
  {
    if (VHead[v] >= 0)
    {
      VE[pos[v] - 1].next = -1;
    }
  }
  Res.virtualPairs = P;
}

// Cost of every live virtual pair, written into both entries by the lower endpoint (one writer
// per pair: independent of the threads).
void Decimator::virtualCosts()
{
  parallelChunks(
    NV, 2048,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        if (V[v].flags & kDead)
        {
          continue;
        }
        walkVirtualConst(v,
          [&](std::int32_t ve, std::int32_t x)
          {
            if (x > v)
            {
              setVirtualCost(ve, pairCost(v, x));
            }
          });
      }
    },
    Opt.threads);
}
} // namespace detail
} // namespace um
