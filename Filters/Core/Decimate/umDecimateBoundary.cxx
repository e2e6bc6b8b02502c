// Decimator: the boundary search (vertices with an edge of one face), their flags and
// constraint planes, and the costs at the boundary after it. See umDecimator.h.
#include "umDecimator.h"

#include "umParallel.h"

#include <algorithm>
#include <utility>
#include <vector>

namespace um
{
namespace detail
{
// True when no edge at v has exactly one face (FanCheck, see umDecimator.h).
bool Decimator::closedFan(std::int32_t v) const
{
  FanCheck fan;
  walkConst(v, [&](std::int32_t, std::int32_t f, std::int32_t k) { fan.add(F[f], k); });
  return fan.closed();
}

// The exact boundary test of v (an edge at v with one face): marks v kBoundary (and kLocked with
// lockBoundary) and adds its boundary constraint planes, after its face planes. Returns whether
// v is a boundary vertex. cnt, cntN: scratch.
bool Decimator::markBoundary(std::int32_t v,
  std::vector<std::pair<std::int32_t, std::int32_t>>& cnt, std::vector<std::int32_t>& cntN)
{
  const bool boundary = boundaryPlanes();
  Quadric& Q = V[v].q;
  cnt.clear(); // (neighbour, face)
  cntN.clear();
  walkConst(v,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      for (int j = 1; j <= 2; ++j)
      {
        const std::int32_t x = corner(3 * f + (k + j) % 3);
        std::size_t i = 0;
        for (; i < cnt.size(); ++i)
        {
          if (cnt[i].first == x)
          {
            break;
          }
        }
        if (i == cnt.size())
        {
          cnt.emplace_back(x, f);
          cntN.push_back(1);
        }
        else
        {
          ++cntN[i];
        }
      }
    });
  bool isBoundary = false;
  for (std::size_t i = 0; i < cnt.size(); ++i)
  {
    if (cntN[i] != 1)
    {
      continue;
    }
    isBoundary = true;
    if (!boundary)
    {
      continue;
    }
    const std::int32_t f = cnt[i].second;
    const Vec3& p0 = V[corner(3 * f)].p;
    const Vec3& p1 = V[corner(3 * f + 1)].p;
    const Vec3& p2 = V[corner(3 * f + 2)].p;
    PairCost::addEdgePlane(
      Q, V[v].p, V[cnt[i].first].p - V[v].p, (p1 - p0).cross(p2 - p0), Opt.boundaryWeight);
  }
  if (isBoundary)
  {
    V[v].flags |= kBoundary | (Opt.lockBoundary ? kLocked : 0);
  }
  return isBoundary;
}

// The boundary search after the initial costs (no virtual pairs): the exact test on the
// candidates (markBoundary(): flags, constraint planes), then, as if the planes had been there
// from the start, the costs of the pairs at boundary vertices are evaluated again and the
// cheapest pair cost of these vertices and their neighbours (in HPos, for the mean) is taken
// again from the slots. A pair (b,x) is evaluated from b when x is not a boundary vertex or
// b < x, so every slot has one writer; each vertex's minimum is written by one thread.
void Decimator::boundaryAfterCosts(const std::vector<std::int32_t>& candidates)
{
  if (candidates.empty())
  {
    return;
  }
  std::vector<std::uint8_t> isBoundary(candidates.size(), 0);
  parallelChunks(
    candidates.size(), 256,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, std::int32_t>> cnt;
      std::vector<std::int32_t> cntN;
      for (std::size_t i = b; i < e; ++i)
      {
        isBoundary[i] = markBoundary(candidates[i], cnt, cntN) ? 1 : 0;
      }
    },
    Opt.threads);
  std::vector<std::int32_t> B;
  for (std::size_t i = 0; i < candidates.size(); ++i)
  {
    if (isBoundary[i])
    {
      B.push_back(candidates[i]);
    }
  }
  if (B.empty())
  {
    return;
  }
  parallelFor(
    B.size(),
    [&](std::size_t i)
    {
      const std::int32_t v = B[i];
      walkConst(v,
        [&](std::int32_t, std::int32_t f, std::int32_t k)
        {
          Face& fc = F[f];
          const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
          if (!(V[xn].flags & kBoundary) || v < xn)
          {
            fc.cost[k] = gateLine(f, k, pairCost(v, xn));
          }
          if (!(V[xp].flags & kBoundary) || v < xp)
          {
            fc.cost[(k + 2) % 3] = gateLine(f, (k + 2) % 3, pairCost(v, xp));
          }
        });
    },
    Opt.threads, 256);
  std::vector<std::int32_t> touched;
  for (const std::int32_t v : B)
  {
    touched.push_back(v);
    walkConst(v,
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        touched.push_back(F[f].v[(k + 1) % 3]);
        touched.push_back(F[f].v[(k + 2) % 3]);
      });
  }
  std::sort(touched.begin(), touched.end());
  touched.erase(std::unique(touched.begin(), touched.end()), touched.end());
  parallelFor(
    touched.size(),
    [&](std::size_t i)
    {
      const std::int32_t v = touched[i];
      float m = std::numeric_limits<float>::infinity();
      walkConst(v,
        [&](std::int32_t, std::int32_t f, std::int32_t k)
        { m = std::min(m, std::min(F[f].cost[k], F[f].cost[(k + 2) % 3])); });
      HPos[v] = floatBits(m);
    },
    Opt.threads, 256);
}
} // namespace detail
} // namespace um
