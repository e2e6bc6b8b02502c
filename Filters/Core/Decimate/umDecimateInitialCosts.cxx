// Decimator: the initial pair costs, the mean vertex cost, the cost refresh and the global
// queue. See umDecimator.h.
#include "umDecimator.h"

#include "umParallel.h"

#include <algorithm>
#include <limits>
#include <vector>

namespace um
{
namespace detail
{
// withQueue: also fill the global queue (not needed when the parallel phase runs first: its
// lanes build their own queues and the global one is rebuilt after it).
void Decimator::initialCosts(bool withQueue)
{
  // The cheapest pair cost of every vertex (for the mean below) is gathered meanwhile, in HPos
  // (not in use until the queue is built): the bits of a non-negative float order as the float
  // does, so an atomic integer min is the float min, and a min does not depend on the order in
  // which the threads apply it.
  const std::int32_t infBits = floatBits(std::numeric_limits<float>::infinity());
  parallelFor(
    NV, [&](std::size_t v) { HPos[v] = infBits; }, Opt.threads, 16384);
  // 1. Unpenalised cost of every face edge: vertex v evaluates its pairs (v,x) with x > v once
  //    and writes them into the slots of all faces around v holding that edge (the slots of a
  //    pair are written by one vertex only, so the result does not depend on the threads).
  //    The same walks find the candidates of the boundary search when computeQuadrics() left
  //    it (no virtual pairs): vertices whose fan is not closed (FanCheck).
  const bool findBoundary = searchBoundary() && !Virtual;
  const std::size_t costGrain = 2048;
  std::vector<std::vector<std::int32_t>> open(findBoundary ? chunkCount(NV, costGrain) : 0);
  parallelChunks(
    NV, costGrain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, float>> done;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        FanCheck fan;
        done.clear();
        float vMin = std::numeric_limits<float>::infinity();
        auto costTo = [&](std::int32_t x)
        {
          for (const auto& d : done)
          {
            if (d.first == x)
            {
              return d.second;
            }
          }
          const float c = pairCost(v, x);
          done.emplace_back(x, c);
          vMin = std::min(vMin, c);
          atomicMin(HPos[x], floatBits(c));
          return c;
        };
        walkConst(v,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            Face& fc = F[f];
            const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
            if (xn > v)
            {
              fc.cost[k] = gateLine(f, k, costTo(xn));
            }
            if (xp > v)
            {
              fc.cost[(k + 2) % 3] = gateLine(f, (k + 2) % 3, costTo(xp));
            }
            if (findBoundary)
            {
              fan.add(fc, k);
            }
          });
        atomicMin(HPos[v], floatBits(vMin));
        if (findBoundary && !fan.closed())
        {
          open[chunk].push_back(v);
        }
      }
    },
    Opt.threads);
  if (findBoundary)
  {
    std::vector<std::int32_t> candidates;
    for (const auto& part : open)
    {
      candidates.insert(candidates.end(), part.begin(), part.end());
    }
    boundaryAfterCosts(candidates);
  }

  // 2. Mean vertex cost: mean over vertices of their cheapest incident pair (per-chunk partial
  //    sums added in chunk order: independent of the thread count); HPos back to "no entry".
  const std::size_t grain = 4096;
  struct CostSum
  {
    double sum = 0;
    std::size_t count = 0;
  };
  const CostSum total = parallelReduce(
    NV, grain, CostSum{},
    [&](std::size_t b, std::size_t e)
    {
      CostSum part;
      for (std::size_t v = b; v < e; ++v)
      {
        const float m = bitsFloat(HPos[v]);
        HPos[v] = -1;
        if (m < std::numeric_limits<float>::infinity())
        {
          part.sum += m;
          ++part.count;
        }
      }
      return part;
    },
    [](const CostSum& acc, const CostSum& part) {
      return CostSum{ acc.sum + part.sum, acc.count + part.count };
    },
    Opt.threads);
  Res.meanVertexCost = total.count ? total.sum / static_cast<double>(total.count) : 0.0;
  Penalty = Opt.penalty == FeaturePenalty::Additive ? Opt.penaltyScale * Res.meanVertexCost : 0.0;
  Res.additivePenalty = Penalty;
  CostEst = Res.meanVertexCost;
  Track = Opt.penalty == FeaturePenalty::Additive &&
    Opt.penaltyReference == PenaltyReference::Current && !Opt.featureMask.empty() &&
    Opt.penaltyScale > 0;
  Alpha = 1.0 / 16;

  // The mean vertex cost above is of the edges only, so it does not depend on the distance.
  if (Virtual)
  {
    virtualCosts();
  }

  if (!withQueue)
  {
    return;
  }
  // 3. Cheapest pair of every vertex.
  buildQueue();
}

// Recomputes every cached face-edge cost and the queue (after pairs were blocked).
// onlyBlocked: only the slots holding inf (blocked pairs, pairs with a frozen end) are
// re-evaluated. Every other slot already holds what evalPair gives now, because a collapse
// re-evaluates all pairs of the merged vertex and no other pair's quadrics, positions or flags
// change; so the result is the same as a full refresh, at a fraction of the cost.
void Decimator::refreshAllCosts(bool onlyBlocked)
{
  refreshCosts(onlyBlocked);
  if (Virtual)
  {
    virtualCosts();
  }
  buildQueue();
}

// The cached face-edge costs of refreshAllCosts(); see there.
void Decimator::refreshCosts(bool onlyBlocked)
{
  parallelFor(
    NF,
    [&](std::size_t fi)
    {
      Face& fc = F[fi];
      if (fc.v[0] < 0)
      {
        return;
      }
      for (int k = 0; k < 3; ++k)
      {
        if (onlyBlocked && fc.cost[k] < std::numeric_limits<float>::infinity())
        {
          continue;
        }
        fc.cost[k] =
          gateLine(static_cast<std::int32_t>(fi), k, pairCost(fc.v[k], fc.v[(k + 1) % 3]));
      }
    },
    Opt.threads, 4096);
}

// The global queue: every live vertex keyed by its cheapest pair (from the cached costs).
// Entries in vertex order (parallelPack()), then heapified: the queue does not depend on the
// thread count.
void Decimator::buildQueue()
{
  ScratchVec<float> best(NV);
  parallelPack(
    NV, 8192,
    [&](std::size_t b, std::size_t e)
    {
      std::size_t n = 0;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        HPos[v] = -1;
        V[v].partner = -1;
        if (V[v].flags & kDead)
        {
          continue;
        }
        float bk = std::numeric_limits<float>::infinity();
        std::int32_t bp = -1;
        bestFromCache(v, bk, bp);
        if (bp >= 0 && bk < std::numeric_limits<float>::infinity())
        {
          best[vi] = bk;
          V[v].partner = bp;
          ++n;
        }
      }
      return n;
    },
    [&](std::size_t total)
    {
      if (H.capacity() < NV)
      {
        ScratchVec<HeapEntry>().swap(H);
        H.reserve(NV);
      }
      H.resize(total);
    },
    [&](std::size_t b, std::size_t e, std::size_t i)
    {
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        if (V[v].partner >= 0)
        {
          HPos[v] = static_cast<std::int32_t>(i);
          H[i++] = { best[vi], v };
        }
      }
    },
    Opt.threads);
  heapify();
}
} // namespace detail
} // namespace um
