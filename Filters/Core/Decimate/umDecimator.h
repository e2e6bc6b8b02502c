// The decimation state machine of um::decimate(). Internal to um_decimate.
//
// Data layout (all linear, no per-vertex containers):
//   corners[3f+k]   vertex of corner k of face f (relabelled on collapse)
//   nextCorner[c]   singly linked list of the corners of each vertex (head[v]); dead faces are
//                   unlinked lazily while walking; a collapse splices the list of the removed
//                   vertex onto the survivor's.
//   quadric[v]      10 doubles
//   heap            indexed 4-ary heap of vertices keyed by (cheapest pair key, vertex id),
//                   partner[v] is the other end of that pair.
//   VE, VHead       virtual pairs only (virtualPairDistance > 0): every non-edge pair is two
//                   directed entries, one in the singly linked list of each endpoint, each knowing
//                   its mirror, so a merge renames and re-costs the other side in O(1) per pair.
//
// Its steps live in umDecimateSetup.cxx (input checks, topology, quadrics),
// umDecimateBoundary.cxx (boundary search, constraint planes), umDecimateVirtual.cxx (virtual
// pairs), umDecimateInitialCosts.cxx (initial costs, refresh, queue build),
// umDecimateLegality.cxx (the safety checks, one function a rule), umDecimateLines.cxx
// (FeaturePenalty::Lines: feature edges, their planes, rule and carry-over),
// umDecimateLindstromTurk.cxx (DecimateCost::LindstromTurk: regions, refresh),
// umDecimateCollapse.cxx (heap, collapse, the greedy loop), umDecimateCompact.cxx and
// umDecimate.cxx (parallel phase, output, run and its stops), umDecimateChain.cxx (decimateChain():
// levels as stops). Cost and placement: umDecimateCost.h.
#pragma once

#include "umDecimate.h"
#include "umDecimateCost.h"
#include "umDecimateRecords.h"

#include <array>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

namespace um
{
namespace detail
{
// The decimation state machine. Copying a Decimator gives a lane: it shares the bulk data
// (reference members) and owns its heap, scratch and counters.
class Decimator
{
public:
  Decimator(const TriangleMesh& in, const DecimateOptions& opt, SharedData& sh)
    : In(in)
    , Opt(opt)
    , NV(sh.NV)
    , NF(sh.NF)
    , Center(sh.Center)
    , V(sh.V)
    , F(sh.F)
    , HPos(sh.HPos)
    , SrcA(sh.SrcA)
    , SrcB(sh.SrcB)
    , Orig(sh.Orig)
    , SrcT(sh.SrcT)
    , CosMax(sh.CosMax)
    , VE(sh.VE)
    , VHead(sh.VHead)
    , FE(sh.FE)
    , LF(sh.LF)
    , FitSamples(sh.FitSamples)
    , FitNormals(sh.FitNormals)
    , Virtual(opt.virtualPairDistance > 0)
    , PlainKeys(opt.featureMask.empty() || opt.penalty == FeaturePenalty::Lock ||
        opt.penalty == FeaturePenalty::Lines)
    , Lines(opt.penalty == FeaturePenalty::Lines && !opt.featureEdges.empty())
    , LT(opt.cost == DecimateCost::LindstromTurk)
  {
    Cuts = opt.cutHandles && opt.preventNonManifold && !Virtual;
    // Each cut adds 3 vertices and 2 faces: a bound keeps a mesh of many tiny loops from
    // growing without end.
    MaxCuts = Cuts ? in.triangles.size() / 32 + 64 : 0;
  }
  Decimator(const Decimator&) = default;
  DecimateResult run();
  // Where a run stops and is taken: a face target (targetFaces >= 0, else from targetReduction,
  // as DecimateOptions) and a queue-key bound (maxError, < 0: none).
  struct Stop
  {
    std::int64_t targetFaces;
    double targetReduction;
    double maxError;
  };
  // One collapse sequence through stops of non-increasing face target: the parallel phase aims
  // at the first stop, each stop's result is a copy of the state when it is reached (the last
  // one takes the state itself). run() is runStops() with the one stop of the options.
  std::vector<DecimateResult> runStops(const std::vector<Stop>& stops);
  // The caller's triangle list, freed once the working topology is built (decimate(&&)).
  std::vector<Tri>* ReleaseTriangles = nullptr;

private:
  struct RingFace
  {
    std::int32_t f;
    std::int32_t k; // corner slot of the centre vertex
  };
  enum Reason
  {
    Ok = 0,
    Link,
    Topology,
    Normal,
    Quality,
    Valence,
    Line
  };

  // ---- topology helpers
  // A position in the corner list of vertex v: c the current corner (-1: end), prev the last
  // live corner passed (-1: none).
  struct WalkCursor
  {
    std::int32_t v, prev, c;
  };
  WalkCursor walkStart(std::int32_t v) const { return { v, -1, V[v].head }; }
  // One step of a walk: unlinks the current corner if its face is dead, else calls fn(c, f, k).
  template <class Fn>
  void walkStep(WalkCursor& x, Fn&& fn)
  {
    const std::int32_t n = nextOf(x.c);
    const std::int32_t f = x.c / 3;
    if (dead(f))
    {
      if (x.prev < 0)
      {
        V[x.v].head = n;
      }
      else
      {
        nextOf(x.prev) = n;
      }
    }
    else
    {
      fn(x.c, f, x.c - 3 * f);
      x.prev = x.c;
    }
    x.c = n;
  }
  // fn(corner, face, slot) for every live corner of v, in list order; unlinks dead corners.
  template <class Fn>
  void walk(std::int32_t v, Fn&& fn)
  {
    for (WalkCursor x = walkStart(v); x.c >= 0;)
    {
      walkStep(x, fn);
    }
  }
  // walk(a, fa) and walk(b, fb) advanced in lockstep: the two corner lists are independent
  // chains of dependent loads, so stepping both at once overlaps their cache misses. Each fn
  // sees its own list in the order walk() gives.
  template <class FnA, class FnB>
  void walkTwo(std::int32_t a, FnA&& fa, std::int32_t b, FnB&& fb)
  {
    WalkCursor xa = walkStart(a), xb = walkStart(b);
    while (xa.c >= 0 && xb.c >= 0)
    {
      walkStep(xa, fa);
      walkStep(xb, fb);
    }
    while (xa.c >= 0)
    {
      walkStep(xa, fa);
    }
    while (xb.c >= 0)
    {
      walkStep(xb, fb);
    }
  }
  // Read-only walk (parallel init, no dead faces yet).
  template <class Fn>
  void walkConst(std::int32_t v, Fn&& fn) const
  {
    for (std::int32_t c = V[v].head; c >= 0; c = nextOf(c))
    {
      const std::int32_t f = c / 3;
      if (F[f].v[0] >= 0)
      {
        fn(c, f, c - 3 * f);
      }
    }
  }

  // Virtual pair entries of v (fn(entry, partner)); unlinks dead entries.
  template <class Fn>
  void walkVirtual(std::int32_t v, Fn&& fn)
  {
    std::int32_t prev = -1;
    std::int32_t e = VHead[v];
    while (e >= 0)
    {
      const std::int32_t n = VE[e].next;
      if (VE[e].partner < 0)
      {
        if (prev < 0)
        {
          VHead[v] = n;
        }
        else
        {
          VE[prev].next = n;
        }
      }
      else
      {
        fn(e, VE[e].partner);
        prev = e;
      }
      e = n;
    }
  }
  template <class Fn>
  void walkVirtualConst(std::int32_t v, Fn&& fn) const
  {
    for (std::int32_t e = VHead[v]; e >= 0; e = VE[e].next)
    {
      if (VE[e].partner >= 0)
      {
        fn(e, VE[e].partner);
      }
    }
  }
  void killVirtual(std::int32_t e)
  {
    VE[e].partner = -1;
    VE[VE[e].mirror].partner = -1;
  }
  void setVirtualCost(std::int32_t e, float c)
  {
    VE[e].cost = c;
    VE[VE[e].mirror].cost = c;
  }

  // ---- pair evaluation (the policy: umDecimateCost.h): cost (unpenalised) and key; symmetric
  // in (a,b).
  double evalPair(std::int32_t a, std::int32_t b, Vec3& p, double* rawOut = nullptr) const
  {
    if (a > b)
    {
      std::swap(a, b);
    }
    double raw;
    if (LT)
    {
      if (((V[a].flags & kLocked) && (V[b].flags & kLocked)) ||
        ((V[a].flags | V[b].flags) & kFrozen))
      {
        // Not collapsible; and a frozen end's faces may belong to another lane (parallel
        // phase): not read.
        if (rawOut)
        {
          *rawOut = kInf;
        }
        return kInf;
      }
      LindstromTurkCost::Region R;
      ltRegion(a, b, R);
      raw = LindstromTurkCost::pairCost(V[a], V[b], R, Opt, p);
    }
    else
    {
      raw = PairCost::pairCost(V[a], V[b], Opt, p);
    }
    if (rawOut)
    {
      *rawOut = raw;
    }
    if (raw != kInf && ((V[a].flags | V[b].flags) & kFeature))
    {
      return penalise(raw);
    }
    return raw;
  }
  // The unpenalised cost of (a,b) as the slots cache it (float).
  float pairCost(std::int32_t a, std::int32_t b) const
  {
    Vec3 p;
    double raw;
    evalPair(a, b, p, &raw);
    return static_cast<float>(raw);
  }
  // Whether the input's boundary is searched (constraint planes or locks), and whether the
  // boundary vertices get constraint planes.
  bool boundaryPlanes() const { return Opt.boundaryConstraints && Opt.boundaryWeight > 0; }
  // (LT: its boundary terms read the kBoundary flags.)
  bool searchBoundary() const { return boundaryPlanes() || Opt.lockBoundary || LT; }
  // DecimateCost::LindstromTurk (umDecimateLindstromTurk.cxx): the current faces around a and
  // b summed into R; after a collapse at u, the cached costs of every pair at a neighbour of u
  // and the queue entries of the neighbours and of their neighbours.
  void ltRegion(std::int32_t a, std::int32_t b, LindstromTurkCost::Region& R) const;
  void ltRefresh(std::int32_t u);
  void ltFace(std::int32_t f)
  {
    const Face& fc = F[f];
    const Vec3& p0 = V[fc.v[0]].p;
    const Vec3& p1 = V[fc.v[1]].p;
    const Vec3& p2 = V[fc.v[2]].p;
    SharedData::LtFace& d = LF[f];
    d.n = (p1 - p0).cross(p2 - p0);
    d.L = d.n.dot(p0);
    d.s = p0 + p1 + p2;
  }
  // Queue key of the pair (a,b) from its cached unpenalised cost.
  float keyOf(float raw, std::int32_t a, std::int32_t b) const
  {
    if (PlainKeys)
    {
      // With no penalised vertex the key is the cost: the records of a and b need not be read
      // (in the ring walks of recompute() they are the vertices around the neighbours, mostly
      // not in cache). A frozen end is in the cost itself then, see blockFrozenPairs().
      return raw;
    }
    const std::uint8_t fl = V[a].flags | V[b].flags;
    if (fl & kFrozen)
    {
      return std::numeric_limits<float>::infinity();
    }
    if ((fl & kFeature) && raw < std::numeric_limits<float>::infinity())
    {
      return static_cast<float>(penalise(raw));
    }
    return raw;
  }
  double penalise(double raw) const { return PairCost::penalise(raw, Opt, Penalty); }

  // ---- heap
  void heapSet(std::int32_t v, float key);
  void heapRemove(std::int32_t v);
  // v's queue entry: its cheapest pair (key, partner), or none when there is no finite one.
  void setCheapest(std::int32_t v, float key, std::int32_t partner)
  {
    if (partner >= 0 && key < std::numeric_limits<float>::infinity())
    {
      V[v].partner = partner;
      heapSet(v, key);
    }
    else
    {
      V[v].partner = -1;
      heapRemove(v);
    }
  }
  void heapify();
  void siftUp(std::size_t i);
  void siftDown(std::size_t i);
  void place(std::size_t i, const HeapEntry& e)
  {
    H[i] = e;
    HPos[e.v] = static_cast<std::int32_t>(i);
  }

  // ---- steps
  void validateInput();
  void buildTopology();
  void linkCorners(std::size_t vb, std::size_t ve);
  void computeQuadrics();
  // The fast test of the boundary search: the vertices that follow a vertex in its faces and
  // those that precede it, fed corner by corner. When they are the same multiset, every
  // neighbour is counted an even number of times, so no edge at the vertex has exactly one
  // face. That holds at every interior vertex of an oriented surface and costs a few dozen
  // comparisons; markBoundary()'s per-neighbour count runs where it fails (boundaries, and fans
  // too large for the arrays here or not consistently oriented).
  struct FanCheck
  {
    static constexpr int kMax = 24;
    std::int32_t nx[kMax], pv[kMax];
    int d = 0;
    void add(const Face& fc, std::int32_t k)
    {
      if (d < kMax)
      {
        nx[d] = fc.v[(k + 1) % 3];
        pv[d] = fc.v[(k + 2) % 3];
      }
      ++d;
    }
    bool closed() const
    {
      if (d == 0 || d > kMax)
      {
        return false;
      }
      // Every next vertex matched to a distinct equal previous one (faster than sorting both).
      std::uint32_t used = 0;
      for (int i = 0; i < d; ++i)
      {
        int j = 0;
        while (j < d && (pv[j] != nx[i] || (used >> j & 1u)))
        {
          ++j;
        }
        if (j == d)
        {
          return false;
        }
        used |= 1u << j;
      }
      return true;
    }
  };
  bool closedFan(std::int32_t v) const;
  bool markBoundary(std::int32_t v, std::vector<std::pair<std::int32_t, std::int32_t>>& cnt,
    std::vector<std::int32_t>& cntN);
  void boundaryAfterCosts(const std::vector<std::int32_t>& candidates);
  void buildVirtualPairs();
  // FeaturePenalty::Lines (umDecimateLines.cxx): feature edge bits, line/corner flags and
  // constraint planes; the cost of a face slot with the line rule applied; the feature edges
  // carried to the survivor of a collapse.
  void markFeatureLines();
  void moveLinesToApex();
  bool apexOf(std::int32_t v, double inner, double outer, Vec3& apex) const;
  float gateLine(std::int32_t f, std::int32_t slot, float c) const
  {
    if (!Lines)
    {
      return c;
    }
    const Face& fc = F[f];
    const std::uint8_t both = V[fc.v[slot]].flags & V[fc.v[(slot + 1) % 3]].flags;
    return (both & kOnLine) && !(FE[f] >> slot & 1) ? std::numeric_limits<float>::infinity() : c;
  }
  bool featureSlot(std::int32_t f, std::int32_t k, std::int32_t x, std::int32_t& slot) const
  {
    const Face& fc = F[f];
    slot = fc.v[(k + 1) % 3] == x ? k : fc.v[(k + 2) % 3] == x ? (k + 2) % 3 : -1;
    return slot >= 0 && (FE[f] >> slot & 1);
  }
  void carryLines(std::int32_t u, std::uint32_t base, std::uint32_t nn);
  void releaseLines();
  void virtualCosts();
  void initialCosts(bool withQueue);
  void recompute(std::int32_t v);
  void blockPair(std::int32_t u, std::int32_t w);
  // In face fc, whose corner k is one end of a pair, the slot of the pair with w set to inf.
  static void blockSlot(Face& fc, std::int32_t k, std::int32_t w)
  {
    if (fc.v[(k + 1) % 3] == w)
    {
      fc.cost[k] = std::numeric_limits<float>::infinity();
    }
    else if (fc.v[(k + 2) % 3] == w)
    {
      fc.cost[(k + 2) % 3] = std::numeric_limits<float>::infinity();
    }
  }
  void bestFromCache(std::int32_t v, float& bk, std::int32_t& bp) const;
  void considerCorner(
    std::int32_t v, const Face& fc, std::int32_t k, float& bk, std::int32_t& bp) const;
  // Same for the virtual pair entry e of v (partner x).
  void considerVirtual(
    std::int32_t v, std::int32_t e, std::int32_t x, float& bk, std::int32_t& bp) const
  {
    const float kx = keyOf(VE[e].cost, v, x);
    if (kx < bk || (kx == bk && x < bp))
    {
      bk = kx;
      bp = x;
    }
  }
  void refreshAllCosts(bool onlyBlocked = false);
  void refreshCosts(bool onlyBlocked);
  void buildQueue();
  void compact();
  ScratchVec<float> cheapestKeys() const;
  // Legality (umDecimateCollapse.cxx): check() gathers the rings, then one function a rule.
  Reason check(std::int32_t u, std::int32_t w, const Vec3& p);
  void gatherRings(std::int32_t u, std::int32_t w);
  Reason checkValence() const;
  Reason checkLinkCondition() const;
  Reason checkTopology();
  Reason checkLocks(std::int32_t u, std::int32_t w);
  Reason checkLockedBorder(std::int32_t u, std::int32_t w) const;
  Reason checkLines(std::int32_t u, std::int32_t w);
  Reason checkNewFaces(std::int32_t u, std::int32_t w, const Vec3& p) const;
  bool normalRule(const Vec3& pc, const Vec3& pa, const Vec3& pb, const Vec3& nNew, double lNew2,
    std::uint32_t n0) const;
  bool qualityRule(double qNewMin) const;
  void collapse(std::int32_t u, std::int32_t w, const Vec3& p);
  // DecimateOptions::cutHandles (umDecimateHandleCut.cxx): after check() refused (u,w) for a
  // 3-edge loop that is not a face, cut along the loop and close both sides; true if it cut.
  bool cutHandle(std::int32_t u, std::int32_t w);
  bool loopSide(std::int32_t v, std::int32_t pr, std::int32_t su, std::vector<std::int32_t>& side);
  std::int32_t duplicateVertex(std::int32_t v);
  void splitCornerList(std::int32_t v, std::int32_t nv);
  bool featureEdge(std::int32_t x, std::int32_t y);
  void addCap(std::int32_t a, std::int32_t b, std::int32_t c);
  bool loopSeparates(const std::int32_t loop[3]);
  void offer(std::int32_t x, float fk, std::int32_t u, std::int32_t w);
  void countReject(Reason r)
  {
    switch (r)
    {
      case Link:
        ++Res.rejectedLink;
        break;
      case Topology:
        ++Res.rejectedTopology;
        break;
      case Normal:
        ++Res.rejectedNormal;
        break;
      case Quality:
        ++Res.rejectedQuality;
        break;
      case Valence:
        ++Res.rejectedValence;
        break;
      case Line:
        ++Res.rejectedLine;
        break;
      default:
        break;
    }
  }
  void buildOutput(DecimateResult& out) const;
  bool collapseLoop(std::size_t target, bool report);
  int partitionCount(std::size_t target) const;
  void blockFrozenPairs();
  void parallelPhase(std::size_t target, int P);
  void parallelRound(std::size_t target, int P, bool shifted, double fraction, float keyLimit,
    const ScratchVec<float>* keys);

  const TriangleMesh& In;
  const DecimateOptions& Opt;
  DecimateResult Res;

  std::size_t& NV;
  std::size_t& NF;
  Vec3& Center;
  ScratchVec<Vertex>& V;
  ScratchVec<Face>& F;
  ScratchVec<std::int32_t>& HPos;
  ScratchVec<std::int32_t>& SrcA;
  ScratchVec<std::int32_t>& SrcB;
  ScratchVec<std::int32_t>& Orig;
  ScratchVec<float>& SrcT;
  double& CosMax;
  std::vector<VirtualEntry>& VE;
  std::vector<std::int32_t>& VHead;
  std::vector<std::uint8_t>& FE;
  std::vector<SharedData::LtFace>& LF;
  std::vector<std::int32_t>& FitSamples;
  std::vector<Vec3>& FitNormals;
  // Virtual pairs on: serial only (no parallel phase), no link/topology checks (validated).
  const bool Virtual;
  // No vertex is penalised (no feature mask, or features locked): keyOf() is the cost.
  const bool PlainKeys;
  // FeaturePenalty::Lines with feature edges: FE, kLine and kCorner are in use.
  const bool Lines;
  // DecimateCost::LindstromTurk: memoryless costs (evalPair), two-ring refresh (collapse).
  const bool LT;
  // cutHandles with the link condition on, in the serial pass (a lane never cuts: it would add
  // records to the shared arrays); at most MaxCuts cuts a run.
  bool Cuts = false;
  std::size_t MaxCuts = 0;
  std::vector<std::array<std::int32_t, 3>> CutFan; // loopSide(): corner, next, previous vertex
  std::vector<std::int32_t> CutSide[3];
  std::vector<std::int32_t> CutQueue[2]; // loopSeparates(): left and right searches
  std::vector<std::int32_t> LtTouched;
  std::vector<std::pair<std::int32_t, float>> LtDone;
  // The feature edges in working vertex ids (buildTopology(); freed by markFeatureLines()).
  std::vector<std::array<std::int32_t, 2>> LineEdges;
  std::vector<std::int32_t> LineCarry; // collapse(): opposite vertices of killed feature edges
  std::vector<std::uint8_t> NbrFeat;
  // Additive penalty currently added to the key of a penalised pair. Owned by each lane of the
  // parallel phase (never shared between threads). With PenaltyReference::Current it only grows:
  // after every unpenalised collapse, once penaltyScale * CostEst passes it, it is set 25% above
  // (trackCost()), where CostEst is an exponential moving average (weight Alpha) of the raw cost
  // of the unpenalised collapses, starting at the input meanVertexCost. Heap keys of penalised
  // pairs made with an older Penalty are therefore lower bounds, re-keyed lazily when they reach
  // the top.
  double Penalty = 0;
  double CostEst = 0;
  double Alpha = 0;
  bool Track = false;          // Additive + PenaltyReference::Current + a feature mask
  std::int32_t LastRekey = -1; // vertex re-keyed last, since the last collapse
  void trackCost(double raw)
  {
    CostEst += Alpha * (raw - CostEst);
    // The penalty moves in steps (when the tracked value passes it, it is set 25% above), so
    // that penalised keys go stale rarely: each stale key costs a re-key when it reaches the
    // top (figures: Documentation/FeaturePreservingDecimate.md, "Design notes").
    const double tracked = Opt.penaltyScale * CostEst;
    if (tracked > Penalty)
    {
      Penalty = kPenaltyStep * tracked;
    }
  }
  std::int32_t& corner(std::int32_t c) { return F[c / 3].v[c % 3]; }
  std::int32_t corner(std::int32_t c) const { return F[c / 3].v[c % 3]; }
  std::int32_t& nextOf(std::int32_t c) { return F[c / 3].next[c % 3]; }
  std::int32_t nextOf(std::int32_t c) const { return F[c / 3].next[c % 3]; }
  bool dead(std::int32_t f) const { return F[f].v[0] < 0; }
  ScratchVec<HeapEntry> H;
  // The stop's maxError (collapseLoop(): >= 0, stop before a key above it).
  double MaxError = -1;
  // A lane of parallel round 2 stops before any pair keyed above this (see parallelPhase()).
  float KeyLimit = std::numeric_limits<float>::infinity();
  std::uint32_t Stamp = 0;
  std::size_t StatCheck = 0, StatRecompute = 0, StatRevalidate = 0, StatPop = 0, StatRekey = 0;
  std::size_t Blocked = 0;
  std::size_t SharedFaces = 0; // faces holding both ends of the pair last checked
  std::size_t LiveFaces = 0;
  double MeanFaceArea = 0; // of the working input faces, set by buildTopology()
  std::size_t ProgStart = 0, ProgRemove = 0;

  // What gatherRings() counts on the rings of the pair being checked.
  struct RingSummary
  {
    std::size_t nu = 0, nw = 0;       // distinct neighbours of u (w included), of w (u included)
    std::size_t common = 0;           // neighbours of both (w, u excluded)
    std::size_t shared = 0;           // faces holding both u and w
    std::size_t remaining = 0;        // faces of the merged vertex
    std::int32_t opp[2] = { -1, -1 }; // vertices opposite the edge (the first two)
    std::size_t nOpp = 0;
    bool oppDistinct = true;
    bool lockedOpposite = false;
    bool uBoundary = false, wBoundary = false;
    std::uint32_t stamp = 0; // the marks of gatherRings(): N(u) only, +1 both, +2 N(w) only
  };
  RingSummary Ring;
  // scratch of check() reused by collapse()
  std::vector<RingFace> RU, RW;
  std::int32_t TailW = -1, TailU = -1;
  std::vector<std::int32_t> Nbrs;
  std::vector<float> NbrRaw;
  std::vector<std::int32_t> VNbrs; // live virtual partners of the merged vertex, see collapse()
  std::vector<float> VNbrRaw;
  std::vector<std::pair<double, std::int32_t>> Cand;

  std::uint32_t newStamp(std::uint32_t step)
  {
    if (Stamp > 0xF0000000u)
    {
      for (Vertex& x : V)
      {
        x.mark = 0;
      }
      Stamp = 0;
    }
    Stamp += step;
    return Stamp;
  }
};

// Keeps in (bk, bp) the cheaper of itself and the two pairs of v in corner k of fc
// (ties: lower vertex index).
inline void Decimator::considerCorner(
  std::int32_t v, const Face& fc, std::int32_t k, float& bk, std::int32_t& bp) const
{
  const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
  const float kn = keyOf(fc.cost[k], v, xn);
  const float kp = keyOf(fc.cost[(k + 2) % 3], v, xp);
  if (kn < bk || (kn == bk && xn < bp))
  {
    bk = kn;
    bp = xn;
  }
  if (kp < bk || (kp == bk && xp < bp))
  {
    bk = kp;
    bp = xp;
  }
}
} // namespace detail
} // namespace um
