// Decimator, FeaturePenalty::Lines: feature lines simplified as curves (their edges marked in
// the faces, line and corner vertices, the constraint planes, the legality rule and what a
// collapse carries over). See umDecimate.h (DecimateOptions::featureEdges).
#include "umDecimator.h"

#include <algorithm>
#include <vector>

namespace um
{
namespace detail
{
// Marks the feature edges in the faces (FE), flags their vertices kLine (two feature edges, or
// one without lockLineEnds) or kCorner | kLocked (another number) and adds the constraint
// planes. A line vertex left with fewer feature edges by later collapses keeps kLine. Serial, in
// face order: independent of the threads.
void Decimator::markFeatureLines()
{
  FE.assign(NF, 0);
  std::vector<std::int32_t> ends;
  ends.reserve(2 * LineEdges.size());
  for (const auto& e : LineEdges)
  {
    const std::int32_t a = e[0], b = e[1];
    bool found = false;
    walkConst(a,
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        std::int32_t slot;
        const Face& fc = F[f];
        slot = fc.v[(k + 1) % 3] == b ? k : fc.v[(k + 2) % 3] == b ? (k + 2) % 3 : -1;
        if (slot >= 0)
        {
          FE[f] |= static_cast<std::uint8_t>(1u << slot);
          found = true;
        }
      });
    if (found)
    {
      ends.push_back(a);
      ends.push_back(b);
    }
  }
  std::vector<std::array<std::int32_t, 2>>().swap(LineEdges);
  std::sort(ends.begin(), ends.end());
  ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
  std::vector<std::int32_t> nb;
  std::size_t degSum = 0;
  for (const std::int32_t v : ends)
  {
    nb.clear();
    walkConst(v,
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        if (FE[f] >> k & 1)
        {
          nb.push_back(F[f].v[(k + 1) % 3]);
        }
        if (FE[f] >> ((k + 2) % 3) & 1)
        {
          nb.push_back(F[f].v[(k + 2) % 3]);
        }
      });
    std::sort(nb.begin(), nb.end());
    const std::size_t deg = std::unique(nb.begin(), nb.end()) - nb.begin();
    degSum += deg;
    if (deg == 2 || (deg == 1 && !Opt.lockLineEnds))
    {
      V[v].flags |= kLine;
      ++Res.lineVertices;
    }
    else
    {
      V[v].flags |= kCorner | ((V[v].flags & kLocked) ? 0 : kLineLock) | kLocked;
      ++Res.lineCorners;
    }
  }
  Res.lineEdges = degSum / 2;
  if (Opt.lineApexRadius > 0)
  {
    moveLinesToApex();
  }
  if (Opt.featureEdgeWeight <= 0)
  {
    return;
  }
  for (std::size_t f = 0; f < NF; ++f)
  {
    if (!FE[f])
    {
      continue;
    }
    const Face& fc = F[f];
    const Vec3& p0 = V[fc.v[0]].p;
    const Vec3 fn = (V[fc.v[1]].p - p0).cross(V[fc.v[2]].p - p0);
    for (int k = 0; k < 3; ++k)
    {
      if (FE[f] >> k & 1)
      {
        const std::int32_t a = fc.v[k], b = fc.v[(k + 1) % 3];
        const Vec3 ed = V[b].p - V[a].p;
        PairCost::addEdgePlane(V[a].q, V[a].p, ed, fn, Opt.featureEdgeWeight);
        PairCost::addEdgePlane(V[b].q, V[b].p, ed, fn, Opt.featureEdgeWeight);
      }
    }
  }
}

// The queue ran dry above the face target with the line rules in force (DecimateOptions::
// releaseBlockedLines): every vertex leaves its line and the corners the lines locked are
// unlocked, so the rest of the decimation is that of FeaturePenalty::None. The feature edges
// stay marked (FE) but no rule reads them without kOnLine.
void Decimator::releaseLines()
{
  for (std::size_t v = 0; v < NV; ++v)
  {
    std::uint8_t& fl = V[v].flags;
    if (fl & kLineLock)
    {
      fl = static_cast<std::uint8_t>(fl & ~(kLocked | kLineLock));
    }
    fl = static_cast<std::uint8_t>(fl & ~kOnLine);
  }
  Res.linesReleased = true;
}

// After u took w's faces (collapse()): an edge (u, x) is a feature edge when any face slot of it
// is (the faces relabelled from w carry w's edges; LineCarry holds the opposite vertices whose
// feature edge with w died with its face), so every slot of it is set alike; the new costs of
// the pairs of u (NbrRaw, indexed by the stamps base..base+nn-1) get the line rule.
void Decimator::carryLines(std::int32_t u, std::uint32_t base, std::uint32_t nn)
{
  NbrFeat.assign(nn, 0);
  walk(u,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      const Face& fc = F[f];
      if (FE[f] >> k & 1)
      {
        NbrFeat[V[fc.v[(k + 1) % 3]].mark - base] = 1;
      }
      if (FE[f] >> ((k + 2) % 3) & 1)
      {
        NbrFeat[V[fc.v[(k + 2) % 3]].mark - base] = 1;
      }
    });
  for (const std::int32_t o : LineCarry)
  {
    NbrFeat[V[o].mark - base] = 1;
  }
  walk(u,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      const Face& fc = F[f];
      const std::uint8_t kn = static_cast<std::uint8_t>(1u << k);
      const std::uint8_t kp = static_cast<std::uint8_t>(1u << ((k + 2) % 3));
      FE[f] = static_cast<std::uint8_t>((FE[f] & ~(kn | kp)) |
        (NbrFeat[V[fc.v[(k + 1) % 3]].mark - base] ? kn : 0) |
        (NbrFeat[V[fc.v[(k + 2) % 3]].mark - base] ? kp : 0));
    });
  const std::uint8_t fu = V[u].flags;
  for (std::uint32_t i = 0; i < nn; ++i)
  {
    if ((fu & V[Nbrs[i]].flags & kOnLine) && !NbrFeat[i])
    {
      NbrRaw[i] = std::numeric_limits<float>::infinity();
    }
  }
}

// Two vertices on lines merge only along a feature edge, and not when their lines would fold
// (a common feature neighbour: the two edges to it would become one).
Decimator::Reason Decimator::checkLines(std::int32_t u, std::int32_t w)
{
  if (!Lines || !(V[u].flags & V[w].flags & kOnLine))
  {
    return Ok;
  }
  bool along = false;
  std::int32_t nu[8], nw[8];
  int cu = 0, cw = 0;
  for (const RingFace& r : RU)
  {
    for (int j = 1; j <= 2; ++j)
    {
      const std::int32_t slot = j == 1 ? r.k : (r.k + 2) % 3;
      if (!(FE[r.f] >> slot & 1))
      {
        continue;
      }
      const std::int32_t x = F[r.f].v[(r.k + j) % 3];
      if (x == w)
      {
        along = true;
      }
      else if (cu < 8)
      {
        nu[cu++] = x;
      }
    }
  }
  if (!along)
  {
    return Line;
  }
  for (const RingFace& r : RW)
  {
    for (int j = 1; j <= 2; ++j)
    {
      const std::int32_t slot = j == 1 ? r.k : (r.k + 2) % 3;
      const std::int32_t x = F[r.f].v[(r.k + j) % 3];
      if ((FE[r.f] >> slot & 1) && x != u && cw < 8)
      {
        nw[cw++] = x;
      }
    }
  }
  for (int i = 0; i < cu; ++i)
  {
    for (int j = 0; j < cw; ++j)
    {
      if (nu[i] == nw[j])
      {
        return Line;
      }
    }
  }
  return Ok;
}
} // namespace detail
} // namespace um
