// Decimator legality rules: may the pair (u,w) collapse into a vertex at p? See umDecimator.h.
#include "umDecimator.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace um
{
namespace detail
{
// Legality of collapsing u and w into a vertex at p (the "filter" of the split in
// umDecimateCost.h; PMP's is_collapse_legal): the two rings are gathered once, with the
// prefetching, then each rule decides on them, cheapest first. Fills RU, RW, Nbrs (collapse()
// reuses them).
Decimator::Reason Decimator::check(std::int32_t u, std::int32_t w, const Vec3& p)
{
  ++StatCheck;
  gatherRings(u, w);
  const RingSummary& g = Ring;
  if (g.shared == 0 && !Virtual)
  {
    return Link; // not an edge any more (cannot happen with consistent bookkeeping)
  }
  SharedFaces = g.shared;
  Reason r = Ok;
  if ((r = checkValence()) != Ok || (r = checkLinkCondition()) != Ok ||
    (r = checkTopology()) != Ok || (r = checkLocks(u, w)) != Ok ||
    (r = checkLockedBorder(u, w)) != Ok || (r = checkLines(u, w)) != Ok ||
    (r = checkNewFaces(u, w, p)) != Ok)
  {
    return r;
  }
  return Ok;
}

// The live rings of u and w (RU, RW, with the last corners TailU, TailW), the distinct
// neighbours of the merged vertex (Nbrs) and the counts the rules read (Ring). The walks
// prefetch the neighbour records, both lines (memory-level parallelism for the marking below,
// and for collapse(), which reads their quadrics); the sources of u and w, read by collapse()
// (input points in input order: far apart), are fetched meanwhile as well.
void Decimator::gatherRings(std::int32_t u, std::int32_t w)
{
  RU.clear();
  RW.clear();
  Nbrs.clear();
  TailU = -1;
  if (V[w].head >= 0)
  {
    __builtin_prefetch(&F[V[w].head / 3]);
  }
  for (const std::int32_t x : { u, w })
  {
    __builtin_prefetch(&In.points[SrcA[x]]);
    __builtin_prefetch(&In.points[SrcB[x]]);
    __builtin_prefetch(&SrcT[x]);
  }
  const auto fetch = [&](std::int32_t x)
  {
    const char* rec = reinterpret_cast<const char*>(&V[x]);
    __builtin_prefetch(rec);
    __builtin_prefetch(rec + 64);
    __builtin_prefetch(&HPos[x]);
  };
  TailW = -1;
  walkTwo(
    u,
    [&](std::int32_t c, std::int32_t f, std::int32_t k)
    {
      RU.push_back({ f, k });
      TailU = c;
      fetch(F[f].v[(k + 1) % 3]);
      fetch(F[f].v[(k + 2) % 3]);
    },
    w,
    [&](std::int32_t c, std::int32_t f, std::int32_t k)
    {
      RW.push_back({ f, k });
      TailW = c;
      fetch(F[f].v[(k + 1) % 3]);
      fetch(F[f].v[(k + 2) % 3]);
    });
  RingSummary& g = Ring;
  g = RingSummary();
  const std::uint32_t s = newStamp(3); // s: N(u) only, s+1: both, s+2: N(w) only
  g.stamp = s;
  for (const RingFace& r : RU)
  {
    const std::int32_t a = corner(3 * r.f + (r.k + 1) % 3);
    const std::int32_t b = corner(3 * r.f + (r.k + 2) % 3);
    if (a == w || b == w)
    {
      const std::int32_t o = a == w ? b : a;
      if (g.nOpp < 2)
      {
        g.opp[g.nOpp] = o;
      }
      if (g.nOpp == 1 && g.opp[0] == o)
      {
        g.oppDistinct = false;
      }
      if (V[o].flags & kLocked)
      {
        g.lockedOpposite = true;
      }
      ++g.nOpp;
      ++g.shared;
    }
    for (std::int32_t x : { a, b })
    {
      if (V[x].mark != s)
      {
        V[x].mark = s;
        ++g.nu;
        if (x != w)
        {
          Nbrs.push_back(x);
        }
      }
    }
  }
  for (const RingFace& r : RW)
  {
    for (int j = 1; j <= 2; ++j)
    {
      const std::int32_t x = corner(3 * r.f + (r.k + j) % 3);
      if (V[x].mark == s)
      {
        if (x != w)
        {
          V[x].mark = s + 1;
          ++g.nw;
          ++g.common;
        }
      }
      else if (V[x].mark != s + 1 && V[x].mark != s + 2)
      {
        V[x].mark = s + 2;
        ++g.nw;
        if (x != u)
        {
          Nbrs.push_back(x);
        }
      }
    }
  }
  g.uBoundary = g.nu != RU.size();
  g.wBoundary = g.nw != RW.size();
  g.remaining = RU.size() + RW.size() - 2 * g.shared;
}

// maxValence: the merged vertex would have too many faces.
Decimator::Reason Decimator::checkValence() const
{
  if (Opt.maxValence > 0 && Ring.remaining > static_cast<std::size_t>(Opt.maxValence))
  {
    return Valence;
  }
  return Ok;
}

// preventNonManifold, the link condition: at most two faces on the edge with distinct opposite
// vertices, the common neighbours are exactly those opposite vertices, and two boundary
// vertices join only along a boundary edge.
Decimator::Reason Decimator::checkLinkCondition() const
{
  if (!Opt.preventNonManifold)
  {
    return Ok;
  }
  const RingSummary& g = Ring;
  if (g.shared > 2 || !g.oppDistinct || g.common != g.shared ||
    (g.uBoundary && g.wBoundary && g.shared != 1))
  {
    return Link;
  }
  return Ok;
}

// preserveTopology: no component vanishes, no tetrahedron folds into a sheet, no triangular
// boundary loop closes.
Decimator::Reason Decimator::checkTopology()
{
  if (!Opt.preserveTopology)
  {
    return Ok;
  }
  const RingSummary& g = Ring;
  if (g.remaining == 0 || (!g.uBoundary && !g.wBoundary && g.remaining < 3))
  {
    return Topology;
  }
  if (g.shared == 1)
  {
    // Opposite vertex whose only face is the one removed: a triangle loop would vanish.
    std::size_t faces = 0;
    walk(g.opp[0], [&](std::int32_t, std::int32_t, std::int32_t) { ++faces; });
    if (faces <= 1)
    {
      return Topology;
    }
  }
  return Ok;
}

// A locked vertex never disappears, whatever the safeguards (without them a collapse may remove
// the last faces of a vertex): neither the survivor, when every face of u and w is one of the
// faces removed, nor a vertex opposite the edge all of whose faces go with it.
Decimator::Reason Decimator::checkLocks(std::int32_t u, std::int32_t w)
{
  const RingSummary& g = Ring;
  if (((V[u].flags | V[w].flags) & kLocked) && g.remaining == 0)
  {
    return Topology;
  }
  if (!g.lockedOpposite)
  {
    return Ok;
  }
  for (const RingFace& r : RU)
  {
    const std::int32_t a = corner(3 * r.f + (r.k + 1) % 3);
    const std::int32_t b = corner(3 * r.f + (r.k + 2) % 3);
    const std::int32_t o = a == w ? b : b == w ? a : -1;
    if (o < 0 || !(V[o].flags & kLocked))
    {
      continue;
    }
    std::size_t removed = 0;
    for (const RingFace& q : RU)
    {
      const std::int32_t qa = corner(3 * q.f + (q.k + 1) % 3);
      const std::int32_t qb = corner(3 * q.f + (q.k + 2) % 3);
      if ((qa == w && qb == o) || (qb == w && qa == o))
      {
        ++removed;
      }
    }
    std::size_t faces = 0;
    walk(o, [&](std::int32_t, std::int32_t, std::int32_t) { ++faces; });
    if (faces <= removed)
    {
      return Topology;
    }
  }
  return Ok;
}

// A locked border is kept edge for edge: a collapse onto a locked vertex on the boundary never
// joins it by a new edge to another locked vertex (lockedMask or lockBoundary; line corners are
// not meant). Why: the border is welded to a copy of it decimated apart (the tiled pipeline's
// seams); a chord between two of its vertices spanning others may be an edge of that copy,
// which then gets a third face. Not a link rule of this mesh: it stays manifold either way.
Decimator::Reason Decimator::checkLockedBorder(std::int32_t u, std::int32_t w) const
{
  const auto lockedByCaller = [&](std::int32_t x)
  { return (V[x].flags & kLocked) && !(V[x].flags & kLineLock); };
  const RingSummary& g = Ring;
  const bool lu = lockedByCaller(u);
  if (Virtual || lu == lockedByCaller(w) || !(g.uBoundary || g.wBoundary))
  {
    return Ok;
  }
  // The survivor is the locked one; its new neighbours are those of the other alone.
  const std::uint32_t otherOnly = lu ? g.stamp + 2 : g.stamp;
  for (const std::int32_t x : Nbrs)
  {
    if (V[x].mark == otherOnly && lockedByCaller(x))
    {
      return Link;
    }
  }
  return Ok;
}

// maxNormalDeviationDeg (normalRule()) on every face that survives the collapse, then
// minTriangleQuality on the new faces against the old ring (qualityRule()). One pass computes
// the geometry of each face for both rules.
Decimator::Reason Decimator::checkNewFaces(std::int32_t u, std::int32_t w, const Vec3& p) const
{
  const bool normals = Opt.maxNormalDeviationDeg > 0;
  const bool quality = Opt.minTriangleQuality > 0;
  if (!normals && !quality)
  {
    return Ok;
  }
  double qNewMin = kInf;
  for (int side = 0; side < 2; ++side)
  {
    const std::vector<RingFace>& R = side == 0 ? RU : RW;
    const std::int32_t other = side == 0 ? w : u;
    for (const RingFace& r : R)
    {
      const std::int32_t a = corner(3 * r.f + (r.k + 1) % 3);
      const std::int32_t b = corner(3 * r.f + (r.k + 2) % 3);
      if (a == other || b == other)
      {
        continue;
      }
      const Vec3& pc = V[corner(3 * r.f + r.k)].p;
      const Vec3& pa = V[a].p;
      const Vec3& pb = V[b].p;
      const Vec3 nNew = (pa - p).cross(pb - p);
      const double lNew2 = nNew.squaredNorm();
      if (normals && !normalRule(pc, pa, pb, nNew, lNew2, F[r.f].n0))
      {
        return Normal;
      }
      if (quality)
      {
        qNewMin = std::min(qNewMin, triQuality(p, pa, pb, std::sqrt(lNew2)));
      }
    }
  }
  if (quality && !qualityRule(qNewMin))
  {
    return Quality;
  }
  return Ok;
}

// A face (pc, pa, pb) whose corner pc moves to p (new cross product nNew, squared norm lNew2)
// keeps a non-zero area, turns by at most maxNormalDeviationDeg and stays within 90 degrees of
// the input face it descends from (normal n0).
bool Decimator::normalRule(const Vec3& pc, const Vec3& pa, const Vec3& pb, const Vec3& nNew,
  double lNew2, std::uint32_t n0) const
{
  const Vec3 nOld = (pa - pc).cross(pb - pc);
  // A face of zero area in the input (Poisson meshes have a few hundred) has no normal to keep:
  // comparing against it rejected every collapse around it, so such faces survived to the
  // output. They are exempt; the collapses that remove them are then allowed.
  const double lOld2 = nOld.squaredNorm();
  const bool oldDegenerate = lOld2 <= 1e-12 * (pa - pc).squaredNorm() * (pb - pc).squaredNorm();
  if (!oldDegenerate)
  {
    const double dot = nOld.dot(nNew);
    if (lNew2 <= 1e-24 * lOld2 || dot <= 0 || dot * dot < CosMax * CosMax * lOld2 * lNew2)
    {
      return false;
    }
  }
  return n0 == kNoNormal || nNew.dot(decodeNormalDirection(n0)) > 0;
}

// The worst new triangle (quality qNewMin) is below minTriangleQuality only if the worst one it
// replaces (the rings of u and w before the collapse) is worse still.
bool Decimator::qualityRule(double qNewMin) const
{
  if (qNewMin >= Opt.minTriangleQuality)
  {
    return true;
  }
  double qOldMin = kInf;
  for (const std::vector<RingFace>* R : { &RU, &RW })
  {
    for (const RingFace& r : *R)
    {
      const Vec3& pc = V[corner(3 * r.f + r.k)].p;
      const Vec3& pa = V[corner(3 * r.f + (r.k + 1) % 3)].p;
      const Vec3& pb = V[corner(3 * r.f + (r.k + 2) % 3)].p;
      qOldMin = std::min(qOldMin, triQuality(pc, pa, pb, (pa - pc).cross(pb - pc).norm()));
    }
  }
  return qNewMin >= qOldMin;
}
} // namespace detail
} // namespace um
