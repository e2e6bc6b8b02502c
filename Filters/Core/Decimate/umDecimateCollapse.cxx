// Decimator greedy loop: the indexed queue, the collapse and its updates (the safety checks are
// in umDecimateLegality.cxx).
// See umDecimator.h.
#include "umDecimator.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace um
{
namespace detail
{
void Decimator::siftUp(std::size_t i)
{
  const HeapEntry e = H[i];
  while (i > 0)
  {
    const std::size_t p = (i - 1) / 4;
    if (!heapLess(e, H[p]))
    {
      break;
    }
    place(i, H[p]);
    i = p;
  }
  place(i, e);
}

void Decimator::siftDown(std::size_t i)
{
  const HeapEntry e = H[i];
  const std::size_t n = H.size();
  for (;;)
  {
    const std::size_t first = 4 * i + 1;
    if (first >= n)
    {
      break;
    }
    std::size_t c = first;
    const std::size_t last = std::min(n, first + 4);
    for (std::size_t j = first + 1; j < last; ++j)
    {
      if (heapLess(H[j], H[c]))
      {
        c = j;
      }
    }
    if (!heapLess(H[c], e))
    {
      break;
    }
    place(i, H[c]);
    i = c;
  }
  place(i, e);
}

// Heap order over the whole of H (bottom-up). An empty queue (nothing collapsible: every vertex
// locked, or a lane with no candidate) is left alone; sifting its root read past the end.
void Decimator::heapify()
{
  for (std::size_t i = H.size() / 4 + 1; H.size() > 1 && i-- > 0;)
  {
    siftDown(i);
  }
}

void Decimator::heapSet(std::int32_t v, float key)
{
  const std::int32_t i = HPos[v];
  if (i < 0)
  {
    H.push_back({ key, v });
    HPos[v] = static_cast<std::int32_t>(H.size() - 1);
    siftUp(H.size() - 1);
    return;
  }
  const float old = H[i].key;
  H[i].key = key;
  if (key < old)
  {
    siftUp(static_cast<std::size_t>(i));
  }
  else
  {
    siftDown(static_cast<std::size_t>(i));
  }
}

void Decimator::heapRemove(std::int32_t v)
{
  const std::int32_t i = HPos[v];
  if (i < 0)
  {
    return;
  }
  HPos[v] = -1;
  const HeapEntry last = H.back();
  H.pop_back();
  if (static_cast<std::size_t>(i) < H.size())
  {
    const HeapEntry old = H[i];
    place(static_cast<std::size_t>(i), last);
    if (heapLess(last, old))
    {
      siftUp(static_cast<std::size_t>(i));
    }
    else
    {
      siftDown(static_cast<std::size_t>(i));
    }
  }
}

// Cheapest pair of v from the cached face-edge costs (ties: lower vertex index).
void Decimator::bestFromCache(std::int32_t v, float& bk, std::int32_t& bp) const
{
  walkConst(
    v, [&](std::int32_t, std::int32_t f, std::int32_t k) { considerCorner(v, F[f], k, bk, bp); });
  if (Virtual)
  {
    walkVirtualConst(v, [&](std::int32_t e, std::int32_t x) { considerVirtual(v, e, x, bk, bp); });
  }
}

// Sets the cached cost of the pair (u,w) to inf in the faces around u.
void Decimator::blockPair(std::int32_t u, std::int32_t w)
{
  walk(u, [&](std::int32_t, std::int32_t f, std::int32_t k) { blockSlot(F[f], k, w); });
}

// Full re-evaluation of the cheapest pair of v (from the cache).
void Decimator::recompute(std::int32_t v)
{
  ++StatRecompute;
  float best = std::numeric_limits<float>::infinity();
  std::int32_t bp = -1;
  walk(v,
    [&](std::int32_t, std::int32_t f, std::int32_t k) // also unlinks dead corners
    { considerCorner(v, F[f], k, best, bp); });
  if (Virtual)
  {
    walkVirtual(v, [&](std::int32_t e, std::int32_t x) { considerVirtual(v, e, x, best, bp); });
  }
  setCheapest(v, best, bp);
}

void Decimator::collapse(std::int32_t u, std::int32_t w, const Vec3& p)
{
  // Relabel w's corners (the shared faces, which contain u, are killed instead) and splice its
  // list onto u's. (RW is the live ring of w and TailW the last corner of its list, see check().)
  LineCarry.clear();
  for (const RingFace& r : RW)
  {
    Face& fc = F[r.f];
    if (fc.v[(r.k + 1) % 3] == u || fc.v[(r.k + 2) % 3] == u)
    {
      if (Lines)
      {
        // The feature edge (w, o) of a face that dies merges with (u, o): remember o.
        const std::int32_t o = fc.v[(r.k + 1) % 3] == u ? fc.v[(r.k + 2) % 3] : fc.v[(r.k + 1) % 3];
        std::int32_t slot;
        if (featureSlot(r.f, r.k, o, slot))
        {
          LineCarry.push_back(o);
        }
      }
      fc.v[0] = -1;
      --LiveFaces;
    }
    else
    {
      fc.v[r.k] = u;
    }
  }
  const std::int32_t tail = TailW;
  if (tail >= 0)
  {
    nextOf(tail) = V[u].head;
    V[u].head = V[w].head;
  }
  V[w].head = -1;

  // Point-data source of the merged vertex.
  if (p == V[u].p)
  {
    // u keeps its source
  }
  else if (p == V[w].p)
  {
    SrcA[u] = SrcA[w];
    SrcB[u] = SrcB[w];
    SrcT[u] = SrcT[w];
  }
  else
  {
    const std::int32_t a = SrcT[u] < 0.5f ? SrcA[u] : SrcB[u];
    const std::int32_t b = SrcT[w] < 0.5f ? SrcA[w] : SrcB[w];
    const Vec3 pa = In.points[a] - Center;
    const Vec3 d = (In.points[b] - Center) - pa;
    const double l2 = d.squaredNorm();
    double t = l2 > 0 ? d.dot(p - pa) / l2 : 0.0;
    t = std::min(1.0, std::max(0.0, t));
    SrcA[u] = a;
    SrcB[u] = b;
    SrcT[u] = static_cast<float>(t);
    if (a == b)
    {
      SrcT[u] = 0.f;
    }
  }
  V[u].p = p;
  if (LT)
  {
    walk(u, [&](std::int32_t, std::int32_t f, std::int32_t) { ltFace(f); });
  }
  PairCost::merge(V[u].q, V[w].q);
  V[u].flags |= V[w].flags & (kFeature | kBoundary | kLocked | kOnLine);
  if ((V[u].flags & kLineLock) && (V[w].flags & kLocked) && !(V[w].flags & kLineLock))
  {
    V[u].flags &= static_cast<std::uint8_t>(~kLineLock); // u took a lock that is not the lines'
  }
  V[w].flags |= kDead;
  heapRemove(w);
  V[w].partner = -1;
  ++Res.collapses;
  if (Virtual)
  {
    // u inherits w's virtual pairs: their other sides are renamed, the pairs with u itself die.
    std::int32_t tail = -1;
    walkVirtual(w,
      [&](std::int32_t e, std::int32_t x)
      {
        if (x == u)
        {
          killVirtual(e);
        }
        else
        {
          VE[VE[e].mirror].partner = u;
        }
        tail = e;
      });
    if (tail >= 0)
    {
      VE[tail].next = VHead[u];
      VHead[u] = VHead[w];
    }
    VHead[w] = -1;
  }

  // Re-evaluate the pairs of u and refresh the cached edge costs of the faces around u.
  const auto nn = static_cast<std::uint32_t>(Nbrs.size());
  const std::uint32_t base = newStamp(nn + 1) - nn;
  NbrRaw.resize(nn);
  for (std::uint32_t i = 0; i < nn; ++i)
  {
    const std::int32_t x = Nbrs[i];
    NbrRaw[i] = pairCost(u, x);
    if (HPos[x] >= 0)
    {
      __builtin_prefetch(&H[HPos[x]]);
    }
    // offer() may walk x's ring (recompute()): its first face.
    if (V[x].head >= 0)
    {
      __builtin_prefetch(&F[V[x].head / 3]);
    }
    V[x].mark = base + i;
  }
  if (Lines)
  {
    carryLines(u, base, nn);
  }
  walk(u,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      Face& fc = F[f];
      fc.cost[k] = NbrRaw[V[fc.v[(k + 1) % 3]].mark - base];
      fc.cost[(k + 2) % 3] = NbrRaw[V[fc.v[(k + 2) % 3]].mark - base];
    });
  if (Virtual)
  {
    // Drop the virtual pairs of u that became edges (partner in Nbrs, marked base..base+nn-1)
    // or duplicates (u and w both paired with x; the stamp base+nn, unused by Nbrs, marks the
    // partners seen), re-cost the others. A partner now farther than the distance stays a
    // candidate (the pair set is fixed, as in Garland-Heckbert).
    const std::uint32_t seen = base + nn;
    VNbrs.clear();
    VNbrRaw.clear();
    walkVirtual(u,
      [&](std::int32_t e, std::int32_t x)
      {
        const std::uint32_t m = V[x].mark;
        if (m >= base && m <= seen)
        {
          killVirtual(e);
          return;
        }
        V[x].mark = seen;
        const float c = pairCost(u, x);
        setVirtualCost(e, c);
        VNbrs.push_back(x);
        VNbrRaw.push_back(c);
      });
  }
  if (LT && Opt.ltTwoRing)
  {
    // Memoryless costs: the pairs around every neighbour changed too.
    ltRefresh(u);
    return;
  }
  // Neighbours take the new pair if cheaper, or re-evaluate (from the cache) when their
  // cheapest pair involved u or w and got more expensive.
  float best = std::numeric_limits<float>::infinity();
  std::int32_t bp = -1;
  auto update = [&](std::int32_t x, float raw)
  {
    const float fk = keyOf(raw, u, x);
    if (fk < best || (fk == best && x < bp))
    {
      best = fk;
      bp = x;
    }
    offer(x, fk, u, w);
  };
  for (std::uint32_t i = 0; i < nn; ++i)
  {
    update(Nbrs[i], NbrRaw[i]);
  }
  for (std::size_t i = 0; i < VNbrs.size(); ++i) // empty unless Virtual
  {
    update(VNbrs[i], VNbrRaw[i]);
  }
  setCheapest(u, best, bp);
}

// Neighbour x of the merged vertex u (w the removed one) whose pair with u now has key fk:
// x takes it if cheaper, or re-evaluates (from the cache) when its cheapest pair involved u or w
// and got more expensive.
inline void Decimator::offer(std::int32_t x, float fk, std::int32_t u, std::int32_t w)
{
  const std::int32_t px = V[x].partner;
  if (px < 0 || HPos[x] < 0)
  {
    recompute(x);
    return;
  }
  const float cur = H[HPos[x]].key;
  if (px == u || px == w)
  {
    // Its cheapest pair changed: still the cheapest if not more expensive than before,
    // since the other pairs of x did not change.
    if (fk <= cur)
    {
      V[x].partner = u;
      heapSet(x, fk);
    }
    else
    {
      recompute(x);
    }
    return;
  }
  if (fk < cur || (fk == cur && u < px))
  {
    V[x].partner = u;
    heapSet(x, fk);
  }
}

// Collapses cheapest first until `target` faces remain, the queue is empty (returns false) or
// maxError stops it (returns true).
bool Decimator::collapseLoop(std::size_t target, bool report)
{
  std::size_t iter = 0;
  while (LiveFaces > target && !H.empty())
  {
    if (report && (++iter & 0x3FFF) == 0 && Opt.progress)
    {
      const double done =
        ProgRemove ? double(ProgStart - std::min(ProgStart, LiveFaces)) / double(ProgRemove) : 1.0;
      reportProgress(Opt.progress, 0.1 + 0.85 * std::min(1.0, done));
    }
    ++StatPop;
    const HeapEntry top = H[0];
    // The next top is most often a child of the root: fetch their records while this pop is
    // processed (the records of a heap top and its partner are the loop's first cache misses).
    for (std::size_t j = 1, je = std::min<std::size_t>(5, H.size()); j < je; ++j)
    {
      const char* rec = reinterpret_cast<const char*>(&V[H[j].v]);
      __builtin_prefetch(rec);
      __builtin_prefetch(rec + 64);
    }
    if (MaxError >= 0 && top.key > MaxError)
    {
      return true;
    }
    if (top.key > KeyLimit)
    {
      return false;
    }
    const std::int32_t u = top.v;
    const std::int32_t w = V[u].partner;
    if (w < 0 || (V[w].flags & kDead))
    {
      recompute(u);
      continue;
    }
    Vec3 p;
    double raw;
    const double key = evalPair(u, w, p, &raw);
    if (key == kInf)
    {
      // Not collapsible (a frozen or twice-locked end) although its cached cost is finite:
      // blocked, so that recompute() takes another pair and the loop cannot spin on this one.
      blockPair(u, w);
      recompute(u);
      continue;
    }
    if (LT && !Opt.ltTwoRing)
    {
      // Lazy LT: the cached cost may predate a collapse next to the pair. If it rose, store
      // the current one and let u take its cheapest pair again.
      const float now = static_cast<float>(raw);
      if (keyOf(now, u, w) > top.key)
      {
        ++StatRekey;
        walk(u,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            Face& fc = F[f];
            if (fc.v[(k + 1) % 3] == w)
            {
              fc.cost[k] = gateLine(f, k, now);
            }
            else if (fc.v[(k + 2) % 3] == w)
            {
              fc.cost[(k + 2) % 3] = gateLine(f, (k + 2) % 3, now);
            }
          });
        if (Virtual)
        {
          // A virtual pair's cost is cached on the pair, not on faces: store it there too, or
          // recompute() would pick the stale cheaper cost again and the loop would not end.
          walkVirtual(u,
            [&](std::int32_t e, std::int32_t x)
            {
              if (x == w)
              {
                setVirtualCost(e, now);
              }
            });
        }
        recompute(u);
        continue;
      }
    }
    const bool penalised = ((V[u].flags | V[w].flags) & kFeature) != 0;
    // The key with the current Penalty where the queue key may be stale (a penalised pair not
    // re-keyed since the last collapse), else the queue key.
    const float fresh =
      Track && penalised && u != LastRekey ? keyOf(static_cast<float>(raw), u, w) : top.key;
    if (fresh > top.key)
    {
      // Stale key (the penalty grew since it was made): bring u up to date and pop again.
      // Unpenalised pairs never take this branch.
      LastRekey = u;
      ++StatRekey;
      if (V[u].flags & kFeature)
      {
        // Every pair of a feature vertex is penalised: a penalty step raises all its keys
        // alike, so w stays its cheapest pair (but for float ties) and only the key moves.
        // Nine in ten of the re-keys (300k on the 412k mesh at 10%, lanes and serial pass) are
        // of feature vertices, and the ring walk of recompute() was most of their cost.
        heapSet(u, fresh);
      }
      else
      {
        // Its cheapest pair may now be an unpenalised one.
        recompute(u);
      }
      continue;
    }
    Reason r = check(u, w, p);
    if (r == Link && Cuts)
    {
      // A handle or neck loop: cut it (a few times at most where several loops pass the
      // edge); the placement is evaluated again on the new rings (LT reads the faces).
      for (int cut = 0; cut < 4 && r == Link && cutHandle(u, w); ++cut)
      {
        evalPair(u, w, p, &raw);
        r = check(u, w, p);
      }
    }
    if (r != Ok)
    {
      // Block the pair until the faces holding it are refreshed (a collapse next to it or the
      // next refresh pass), then both ends take their next cheapest pair.
      countReject(r);
      for (const RingFace& rf : RU)
      {
        blockSlot(F[rf.f], rf.k, w);
      }
      if (Virtual)
      {
        walkVirtual(u,
          [&](std::int32_t e, std::int32_t x)
          {
            if (x == w)
            {
              setVirtualCost(e, std::numeric_limits<float>::infinity());
            }
          });
      }
      ++Blocked;
      recompute(u);
      recompute(w);
      continue;
    }
    // Survivor: a locked/snapped endpoint keeps its index (placement equals its position).
    std::int32_t keep = u, gone = w;
    if (((V[w].flags & kLocked) && !(V[u].flags & kLocked)) || (p == V[w].p && p != V[u].p))
    {
      std::swap(keep, gone);
      std::swap(RU, RW);
      std::swap(TailU, TailW);
    }
    if (Virtual && SharedFaces == 0)
    {
      ++Res.virtualCollapses;
    }
    collapse(keep, gone, p);
    LastRekey = -1;
    if (Track && !penalised)
    {
      trackCost(raw);
    }
  }
  return false;
}
} // namespace detail
} // namespace um
