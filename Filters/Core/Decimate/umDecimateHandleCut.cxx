// Decimator handle cut (DecimateOptions::cutHandles). See umDecimator.h.
//
// Why: on Poisson meshes of buildings most link-condition refusals at small budgets are edges
// (a,b) whose ends share a neighbour c with no face abc: the 3-edge loop a-b-c runs around a
// handle or a neck. Keeping that topology costs faces the geometry needs (ahn3_00717 at 3%:
// 640 of 654 refusals, the target unreachable at 1%). Cutting the surface along the loop and
// closing both sides with a triangle lowers the genus by one (or splits the neck into two
// closed pieces), keeps every edge manifold, and makes the collapse legal.
#include "umDecimator.h"

#include <algorithm>

namespace um
{
namespace detail
{
// The live corners of v from the face holding the half-edge v->su to the face holding pr->v,
// turning around v (each next face holds v->(vertex before v in the face before)): the faces
// on the left of the loop pr->v->su. False unless that chain exists, is unique, and the rest
// of v's corners form the chain from pr back to su (v's fan is one closed cycle).
bool Decimator::loopSide(
  std::int32_t v, std::int32_t pr, std::int32_t su, std::vector<std::int32_t>& side)
{
  CutFan.clear();
  walk(v,
    [&](std::int32_t c, std::int32_t f, std::int32_t k) {
      CutFan.push_back({ c, F[f].v[(k + 1) % 3], F[f].v[(k + 2) % 3] });
    });
  const std::size_t d = CutFan.size();
  // The corner whose next vertex is nx: -1 none, -2 more than one (not manifold).
  const auto find = [&](std::int32_t nx)
  {
    int at = -1;
    for (std::size_t i = 0; i < d; ++i)
    {
      if (CutFan[i][1] == nx)
      {
        if (at >= 0)
        {
          return -2;
        }
        at = static_cast<int>(i);
      }
    }
    return at;
  };
  side.clear();
  std::size_t total = 0;
  for (int part = 0; part < 2; ++part)
  {
    const std::int32_t from = part == 0 ? su : pr, to = part == 0 ? pr : su;
    int i = find(from);
    for (std::size_t steps = 0;; ++steps)
    {
      if (i < 0 || steps >= d)
      {
        return false;
      }
      if (part == 0)
      {
        side.push_back(CutFan[i][0]);
      }
      ++total;
      if (CutFan[i][2] == to)
      {
        break;
      }
      i = find(CutFan[i][2]);
    }
  }
  return total == d;
}

// Whether the loop (loop[0..2], its left faces in CutSide) separates its component: a search
// over the vertices off the loop, from the left and the right neighbours of the loop in turn,
// ends when one side runs out (separating: a neck) or the two meet (a handle). Taking the two
// sides in turn bounds the work by the smaller piece for a neck.
bool Decimator::loopSeparates(const std::int32_t loop[3])
{
  const std::uint32_t s = newStamp(3); // s: on the loop, s + 1: reached from the left, s + 2: right
  for (int i = 0; i < 3; ++i)
  {
    V[loop[i]].mark = s;
  }
  for (auto& q : CutQueue)
  {
    q.clear();
  }
  bool met = false;
  const auto reach = [&](std::int32_t y, int side)
  {
    const std::uint32_t m = V[y].mark;
    if (m == s || m == s + 1 + side)
    {
      return;
    }
    if (m == s + 2 - side)
    {
      met = true;
      return;
    }
    V[y].mark = s + 1 + side;
    CutQueue[side].push_back(y);
  };
  for (int i = 0; i < 3 && !met; ++i)
  {
    const std::vector<std::int32_t>& left = CutSide[i];
    walk(loop[i],
      [&](std::int32_t c, std::int32_t f, std::int32_t k)
      {
        const int side = std::find(left.begin(), left.end(), c) != left.end() ? 0 : 1;
        reach(F[f].v[(k + 1) % 3], side);
        reach(F[f].v[(k + 2) % 3], side);
      });
  }
  std::size_t at[2] = { 0, 0 };
  while (!met)
  {
    for (int side = 0; side < 2 && !met; ++side)
    {
      if (at[side] == CutQueue[side].size())
      {
        return true;
      }
      const std::int32_t x = CutQueue[side][at[side]++];
      walk(x,
        [&](std::int32_t, std::int32_t f, std::int32_t k)
        {
          reach(F[f].v[(k + 1) % 3], side);
          reach(F[f].v[(k + 2) % 3], side);
        });
    }
  }
  return false;
}

// A copy of v (position, quadric, sources, flags) with no corners yet; returns its index.
std::int32_t Decimator::duplicateVertex(std::int32_t v)
{
  Vertex x = V[v];
  x.head = -1;
  x.partner = -1;
  x.mark = 0;
  x.flags &= static_cast<std::uint8_t>(~(kDead | kFrozen));
  const std::int32_t a = SrcA[v], b = SrcB[v], o = Orig[v];
  const float t = SrcT[v];
  V.push_back(x);
  HPos.push_back(-1);
  SrcA.push_back(a);
  SrcB.push_back(b);
  SrcT.push_back(t);
  Orig.push_back(o);
  if (!VHead.empty())
  {
    VHead.push_back(-1);
  }
  return static_cast<std::int32_t>(NV++);
}

// Moves the corners of v that now name nv (relabelled by cutHandle()) to nv's list; both
// lists keep their order.
void Decimator::splitCornerList(std::int32_t v, std::int32_t nv)
{
  std::int32_t head[2] = { -1, -1 }, tail[2] = { -1, -1 };
  for (std::int32_t c = V[v].head; c >= 0;)
  {
    const std::int32_t n = nextOf(c);
    if (!dead(c / 3))
    {
      const int to = corner(c) == nv ? 1 : 0;
      if (tail[to] < 0)
      {
        head[to] = c;
      }
      else
      {
        nextOf(tail[to]) = c;
      }
      tail[to] = c;
    }
    c = n;
  }
  for (int to = 0; to < 2; ++to)
  {
    if (tail[to] >= 0)
    {
      nextOf(tail[to]) = -1;
    }
  }
  V[v].head = head[0];
  V[nv].head = head[1];
}

// Whether the edge (x,y) is a feature edge (FeaturePenalty::Lines), read from a face at it.
bool Decimator::featureEdge(std::int32_t x, std::int32_t y)
{
  bool on = false;
  walk(x,
    [&](std::int32_t, std::int32_t f, std::int32_t k)
    {
      std::int32_t slot;
      on = on || featureSlot(f, k, y, slot);
    });
  return on;
}

// A new face (a,b,c) linked into its corners' lists, its pair costs cached.
void Decimator::addCap(std::int32_t a, std::int32_t b, std::int32_t c)
{
  const auto f = static_cast<std::int32_t>(NF++);
  Face fc;
  fc.v[0] = a;
  fc.v[1] = b;
  fc.v[2] = c;
  fc.n0 = encodeNormal((V[b].p - V[a].p).cross(V[c].p - V[a].p));
  F.push_back(fc);
  if (Lines)
  {
    std::uint8_t bits = 0;
    for (int k = 0; k < 3; ++k)
    {
      if (featureEdge(fc.v[k], fc.v[(k + 1) % 3]))
      {
        bits |= static_cast<std::uint8_t>(1u << k);
      }
    }
    FE.push_back(bits);
  }
  for (int k = 0; k < 3; ++k)
  {
    F[f].next[k] = V[fc.v[k]].head;
    V[fc.v[k]].head = 3 * f + k;
  }
  for (int k = 0; k < 3; ++k)
  {
    F[f].cost[k] = gateLine(f, k, pairCost(fc.v[k], fc.v[(k + 1) % 3]));
  }
  if (LT)
  {
    LF.emplace_back();
    ltFace(f);
  }
  ++LiveFaces;
}

// After check(u, w) refused the pair for the link condition: when the reason is a common
// neighbour c of u and w with no face (u,w,c), the fans of u, w and c are closed manifold
// cycles and the loop does not separate its piece (a handle, not a neck), the surface is cut along
// the loop u->w->c (the faces on its left get copies u', w', c') and both sides are closed, (u,w,c)
// on the right and (u',c',w') on the left. Returns whether it cut (check() must then run again: the
// rings changed).
bool Decimator::cutHandle(std::int32_t u, std::int32_t w)
{
  const RingSummary& g = Ring;
  if (g.shared != 2 || !g.oppDistinct || g.common <= g.shared || g.uBoundary || g.wBoundary ||
    Res.handleCuts >= MaxCuts)
  {
    return false;
  }
  // gatherRings() marked the common neighbours Stamp + 1.
  std::int32_t c = -1;
  for (const std::int32_t x : Nbrs)
  {
    if (V[x].mark == Stamp + 1 && x != g.opp[0] && x != g.opp[1])
    {
      c = x;
      break;
    }
  }
  if (c < 0)
  {
    return false;
  }
  const std::int32_t loop[3] = { u, w, c };
  for (int i = 0; i < 3; ++i)
  {
    if (!loopSide(loop[i], loop[(i + 2) % 3], loop[(i + 1) % 3], CutSide[i]))
    {
      return false;
    }
  }
  if (loopSeparates(loop))
  {
    // A neck: cutting it leaves a closed piece that keeps at least 4 faces, and a thin tube
    // cut at every loop becomes a string of them (a ring of 8 x 48 faces: 14 pieces, 56 faces
    // at a target of 10). The collapse is refused; the tube shrinks along its length instead.
    ++Res.necksKept;
    return false;
  }
  std::int32_t dup[3];
  for (int i = 0; i < 3; ++i)
  {
    dup[i] = duplicateVertex(loop[i]);
  }
  for (int i = 0; i < 3; ++i)
  {
    for (const std::int32_t cn : CutSide[i])
    {
      corner(cn) = dup[i];
    }
  }
  for (int i = 0; i < 3; ++i)
  {
    splitCornerList(loop[i], dup[i]);
  }
  addCap(u, w, c);
  addCap(dup[0], dup[2], dup[1]);
  ++Res.handleCuts;
  // Queue entries: the loop's vertices, their copies and the copies' neighbours, whose pairs
  // with the loop now go to the copies.
  for (int i = 0; i < 3; ++i)
  {
    walk(dup[i],
      [&](std::int32_t, std::int32_t f, std::int32_t k)
      {
        recompute(F[f].v[(k + 1) % 3]);
        recompute(F[f].v[(k + 2) % 3]);
      });
  }
  for (int i = 0; i < 3; ++i)
  {
    recompute(loop[i]);
    recompute(dup[i]);
  }
  return true;
}
} // namespace detail
} // namespace um
