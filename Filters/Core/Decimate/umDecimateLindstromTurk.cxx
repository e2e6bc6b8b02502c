// DecimateCost::LindstromTurk on the Decimator's topology: the region of a pair (the current
// faces around its two ends) and the refresh of the cached costs after a collapse, which moves
// the faces of every neighbour of the survivor. The cost and placement themselves are
// LindstromTurkCost (umDecimateCost.h). See umDecimator.h.
#include "umDecimator.h"

#include <limits>

namespace um
{
namespace detail
{
void Decimator::ltRegion(std::int32_t a, std::int32_t b, LindstromTurkCost::Region& R) const
{
  R.vol.setZero();
  R.bnd.setZero();
  const bool onBoundary = ((V[a].flags | V[b].flags) & kBoundary) != 0;
  const bool shapeTerm = Opt.ltShapeWeight > 0;
  // Directed edges of the region at a or b (boundary search only; boundary vertices are few).
  thread_local std::vector<std::array<std::int32_t, 2>> edges;
  edges.clear();
  auto addFace = [&](std::int32_t f)
  {
    const Face& fc = F[f];
    const Vec3& p0 = V[fc.v[0]].p;
    const Vec3& p1 = V[fc.v[1]].p;
    const Vec3& p2 = V[fc.v[2]].p;
    const Vec3 n = (p1 - p0).cross(p2 - p0);
    const double L = n.dot(p0);
    R.vol.addPlane(n, -L, 1.0);
    R.sumN += n;
    R.sumL += L;
    R.lo = R.lo.cwiseMin(p0).cwiseMin(p1).cwiseMin(p2);
    R.hi = R.hi.cwiseMax(p0).cwiseMax(p1).cwiseMax(p2);
    for (int i = 0; i < 3; ++i)
    {
      const std::int32_t x = fc.v[i];
      if (x != a && x != b)
      {
        const Vec3& px = V[x].p;
        R.linkSum += px;
        if (shapeTerm)
        {
          R.linkSq += px.squaredNorm();
        }
        ++R.linkCount;
      }
      if (onBoundary)
      {
        const std::int32_t y = fc.v[(i + 1) % 3];
        if (x == a || x == b || y == a || y == b)
        {
          edges.push_back({ x, y });
        }
      }
    }
  };
  // The live faces around a, then those around b without a, from the two corner lists in
  // lockstep: they are independent chains of cache misses (most of the time of an LT
  // evaluation), so stepping both at once overlaps them. fromA(f, k): face f with a at corner k.
  auto walk = [&](auto&& fromA, auto&& fromB)
  {
    std::int32_t ca = V[a].head, cb = V[b].head;
    while (ca >= 0 || cb >= 0)
    {
      if (ca >= 0)
      {
        const std::int32_t f = ca / 3;
        const std::int32_t k = ca - 3 * f;
        ca = nextOf(ca);
        if (!dead(f))
        {
          fromA(f, k);
        }
      }
      if (cb >= 0)
      {
        const std::int32_t f = cb / 3;
        const std::int32_t k = cb - 3 * f;
        cb = nextOf(cb);
        const Face& fc = F[f];
        if (!dead(f) && fc.v[(k + 1) % 3] != a && fc.v[(k + 2) % 3] != a)
        {
          fromB(f);
        }
      }
    }
  };
  if (!onBoundary && !shapeTerm)
  {
    // From the per-face data alone: the link sum is the faces' corner sums less the corners
    // at a and b.
    double na = 0, nb = 0;
    int nf = 0;
    auto addCached = [&](std::int32_t f, bool hasA, bool hasB)
    {
      const SharedData::LtFace& d = LF[f];
      R.vol.addPlane(d.n, -d.L, 1.0);
      R.sumN += d.n;
      R.sumL += d.L;
      R.linkSum += d.s;
      na += hasA;
      nb += hasB;
      ++nf;
    };
    walk(
      [&](std::int32_t f, std::int32_t k)
      {
        const Face& fc = F[f];
        addCached(f, true, fc.v[(k + 1) % 3] == b || fc.v[(k + 2) % 3] == b);
      },
      [&](std::int32_t f) { addCached(f, false, true); });
    R.linkSum -= na * V[a].p + nb * V[b].p;
    R.linkCount = 3 * nf - static_cast<int>(na + nb);
    return;
  }
  walk([&](std::int32_t f, std::int32_t) { addFace(f); }, [&](std::int32_t f) { addFace(f); });
  for (const auto& e : edges)
  {
    bool twin = false;
    for (const auto& o : edges)
    {
      if (o[0] == e[1] && o[1] == e[0])
      {
        twin = true;
        break;
      }
    }
    if (twin)
    {
      continue;
    }
    // Boundary edge s -> t (the orientation of its one face).
    const Vec3& s = V[e[0]].p;
    const Vec3& t = V[e[1]].p;
    const Vec3 d = t - s;
    const Vec3 m = d.cross(t);
    // |d x v - d x t|^2 = v^T (|d|^2 I - d d^T) v + 2 (d x (d x t)) . v + |d x t|^2
    const double dd = d.squaredNorm();
    double* q = R.bnd.q;
    q[0] += dd - d.x() * d.x();
    q[1] -= d.x() * d.y();
    q[2] -= d.x() * d.z();
    q[4] += dd - d.y() * d.y();
    q[5] -= d.y() * d.z();
    q[7] += dd - d.z() * d.z();
    const Vec3 lin = d.cross(m);
    q[3] += lin.x();
    q[6] += lin.y();
    q[8] += lin.z();
    q[9] += m.squaredNorm();
    R.E += d;
    R.M += s.cross(t);
    R.boundary = true;
  }
}

void Decimator::ltRefresh(std::int32_t u)
{
  // Stamps: s - 1 marks the neighbours already refreshed (all their pairs are written, both
  // faces of each edge being around them), s the second-ring vertices already listed.
  const std::uint32_t s = newStamp(2);
  const std::uint32_t done = s - 1;
  V[u].mark = done;
  LtTouched.clear();
  for (const std::int32_t x : Nbrs)
  {
    if (V[x].flags & kDead)
    {
      continue;
    }
    LtDone.clear();
    auto costTo = [&](std::int32_t y)
    {
      for (const auto& d : LtDone)
      {
        if (d.first == y)
        {
          return d.second;
        }
      }
      const float c = pairCost(x, y);
      LtDone.emplace_back(y, c);
      if (V[y].mark != done && V[y].mark != s)
      {
        V[y].mark = s;
        LtTouched.push_back(y);
      }
      return c;
    };
    walk(x,
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        Face& fc = F[f];
        const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
        if (V[xn].mark != done)
        {
          fc.cost[k] = gateLine(f, k, costTo(xn));
        }
        if (V[xp].mark != done)
        {
          fc.cost[(k + 2) % 3] = gateLine(f, (k + 2) % 3, costTo(xp));
        }
      });
    V[x].mark = done;
  }
  // Every cached cost at these vertices may have changed, in either direction: full recompute
  // (from the cache) of their queue entries, in a fixed order.
  recompute(u);
  for (const std::int32_t x : Nbrs)
  {
    if (!(V[x].flags & kDead))
    {
      recompute(x);
    }
  }
  for (const std::int32_t y : LtTouched)
  {
    if (!(V[y].flags & kDead))
    {
      recompute(y);
    }
  }
}
} // namespace detail
} // namespace um
