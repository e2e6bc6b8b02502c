// Garland-Heckbert quadric edge-collapse decimation with a feature penalty. See umDecimate.h.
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
#include "umDecimate.h"

#include "umKdTree.h"
#include "umParallel.h"
#include "umRadixSort.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <sstream>

#ifdef __linux__
#include <sys/mman.h>
#endif
#ifdef __GLIBC__
#include <malloc.h> // malloc_trim
#endif

namespace um
{
namespace
{
constexpr std::uint8_t kLocked = 1;
constexpr std::uint8_t kFeature = 2;
constexpr std::uint8_t kDead = 4;
constexpr std::uint8_t kBoundary = 8;
// Border vertex of a partition during the parallel phase: no pair touching it is collapsible.
constexpr std::uint8_t kFrozen = 16;
constexpr double kPenaltyStep = 1.25; // see trackCost()
constexpr double kInf = std::numeric_limits<double>::infinity();
// Memory cap of the virtual pairs: candidate pairs per working vertex, on average (32 bytes per
// pair, so at most 512 bytes per vertex).
constexpr std::size_t kMaxVirtualPairsPerVertex = 16;

struct Quadric
{
  // xx xy xz xw yy yz yw zz zw ww
  double q[10];

  void setZero()
  {
    for (double& v : q)
    {
      v = 0;
    }
  }
  void addPlane(const Vec3& n, double d, double w)
  {
    const double a = n.x(), b = n.y(), c = n.z();
    q[0] += w * a * a;
    q[1] += w * a * b;
    q[2] += w * a * c;
    q[3] += w * a * d;
    q[4] += w * b * b;
    q[5] += w * b * c;
    q[6] += w * b * d;
    q[7] += w * c * c;
    q[8] += w * c * d;
    q[9] += w * d * d;
  }
  void add(const Quadric& o)
  {
    for (int i = 0; i < 10; ++i)
    {
      q[i] += o.q[i];
    }
  }
  double eval(const Vec3& p) const
  {
    const double x = p.x(), y = p.y(), z = p.z();
    return x * (q[0] * x + 2 * (q[1] * y + q[2] * z + q[3])) +
      y * (q[4] * y + 2 * (q[5] * z + q[6])) + z * (q[7] * z + 2 * q[8]) + q[9];
  }
};

inline Quadric sum(const Quadric& a, const Quadric& b)
{
  Quadric r;
  for (int i = 0; i < 10; ++i)
  {
    r.q[i] = a.q[i] + b.q[i];
  }
  return r;
}

// Optimal placement of a pair with summed quadric Q and endpoint positions pa, pb.
// Returns the cost (>= 0) and writes the placement.
double optimalPlacement(const Quadric& Q, const Vec3& pa, const Vec3& pb, Vec3& out)
{
  const double* q = Q.q;
  const double ca = std::max(0.0, Q.eval(pa));
  const double cb = std::max(0.0, Q.eval(pb));
  const Vec3 d = pb - pa;
  const double len2 = d.squaredNorm();
  const double tr = q[0] + q[4] + q[7];
  const double tol = 1e-12 * tr * len2;
  // Endpoint candidate (lower cost, ties -> a).
  const bool preferA = ca <= cb;
  const double cEnd = preferA ? ca : cb;

  // 3x3 solve by cofactors: A p = -b.
  const double a00 = q[0], a01 = q[1], a02 = q[2], a11 = q[4], a12 = q[5], a22 = q[7];
  const double c00 = a11 * a22 - a12 * a12;
  const double c01 = a02 * a12 - a01 * a22;
  const double c02 = a01 * a12 - a02 * a11;
  const double det = a00 * c00 + a01 * c01 + a02 * c02;
  bool haveOpt = false;
  Vec3 p;
  double cOpt = kInf;
  if (tr > 0 && std::abs(det) > 1e-10 * tr * tr * tr)
  {
    const double c11 = a00 * a22 - a02 * a02;
    const double c12 = a01 * a02 - a00 * a12;
    const double c22 = a00 * a11 - a01 * a01;
    const double bx = -q[3], by = -q[6], bz = -q[8];
    const double inv = 1.0 / det;
    p = Vec3((c00 * bx + c01 * by + c02 * bz) * inv, (c01 * bx + c11 * by + c12 * bz) * inv,
      (c02 * bx + c12 * by + c22 * bz) * inv);
    const Vec3 mid = 0.5 * (pa + pb);
    if (p.allFinite() && (p - mid).squaredNorm() <= 16.0 * len2)
    {
      haveOpt = true;
      cOpt = std::max(0.0, Q.eval(p));
    }
  }
  if (!haveOpt)
  {
    // Minimum along the segment.
    const Vec3 Aa(a00 * pa.x() + a01 * pa.y() + a02 * pa.z() + q[3],
      a01 * pa.x() + a11 * pa.y() + a12 * pa.z() + q[6],
      a02 * pa.x() + a12 * pa.y() + a22 * pa.z() + q[8]);
    const Vec3 Ad(a00 * d.x() + a01 * d.y() + a02 * d.z(), a01 * d.x() + a11 * d.y() + a12 * d.z(),
      a02 * d.x() + a12 * d.y() + a22 * d.z());
    const double dAd = d.dot(Ad);
    if (dAd > 1e-14 * tr * len2)
    {
      const double t = -d.dot(Aa) / dAd;
      if (t > 0 && t < 1)
      {
        p = pa + t * d;
        cOpt = std::max(0.0, Q.eval(p));
        haveOpt = true;
      }
    }
  }
  if (!haveOpt || cEnd <= cOpt + tol)
  {
    out = preferA ? pa : pb;
    return cEnd;
  }
  out = p;
  return cOpt;
}

// Reserves a vector's storage and, on Linux, asks for transparent huge pages on it before it is
// touched: the collapse loop reads vertex and face records at random, so TLB misses matter.
template<class T>
void reserveHuge(std::vector<T>& v, std::size_t n)
{
  v.reserve(n);
#ifdef __linux__
  constexpr std::uintptr_t huge = 2u << 20;
  const auto b = reinterpret_cast<std::uintptr_t>(v.data());
  const std::uintptr_t e = b + n * sizeof(T);
  const std::uintptr_t ab = (b + huge - 1) & ~(huge - 1);
  if (e > ab + huge)
  {
    madvise(reinterpret_cast<void*>(ab), (e - ab) & ~(huge - 1), MADV_HUGEPAGE);
  }
#endif
}

inline double triQuality(const Vec3& a, const Vec3& b, const Vec3& c, double area2)
{
  const double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  return s > 0 ? 2.0 * std::sqrt(3.0) * area2 / s : 0.0; // area2 = 2*area
}

// Per-vertex working data, interleaved for cache locality (a pair evaluation touches only the
// records of its two vertices).
// 128 bytes, cache-line aligned: the first line holds what ring walks read of a neighbour
// (position, list head, mark, partner, flags).
struct alignas(64) Vertex
{
  // No zeroing on construction: buildTopology() sets every field in a parallel loop (and
  // computeQuadrics() the quadric), which is also where the pages are first touched.
  Vertex() {}
  Vec3 p;
  std::int32_t head;    // first corner of the vertex's corner list, -1 none
  std::uint32_t mark;   // scratch stamp of the serial phase
  std::int32_t partner; // other end of the vertex's cheapest pair, -1 none
  std::uint8_t flags;
  Quadric q;
};

// Per-face record: the three corners and their next-corner links (corner c = 3f+k).
// A dead face has v[0] = -1.
// cost[k] caches the unpenalised cost (as float) of the pair (v[k], v[k+1]); it is refreshed for
// every face around the merged vertex after a collapse.
struct Face
{
  std::int32_t v[3];
  std::int32_t next[3];
  float cost[3];
  // Unit normal of the input triangle this face descends from (octahedral, 16+16 bits), or
  // kNoNormal for a zero-area input triangle. Faces are never created, only their corners move,
  // so every live face keeps its ancestor: the normal check refuses to turn a face more than 90
  // degrees from it, which the step-by-step 60-degree check alone does not ensure (many small
  // turns add up).
  std::uint32_t n0;
};
constexpr std::uint32_t kNoNormal = 0xFFFFFFFFu;

// Octahedral encoding of a unit vector: exact enough (about 1e-4 rad) for a 90-degree test.
inline std::uint32_t encodeNormal(const Vec3& n)
{
  const double s = std::abs(n.x()) + std::abs(n.y()) + std::abs(n.z());
  if (!(s > 0))
  {
    return kNoNormal;
  }
  double x = n.x() / s, y = n.y() / s;
  if (n.z() < 0)
  {
    const double ox = (1 - std::abs(y)) * (x >= 0 ? 1 : -1);
    const double oy = (1 - std::abs(x)) * (y >= 0 ? 1 : -1);
    x = ox;
    y = oy;
  }
  const auto q = [](double o)
  { return static_cast<std::uint32_t>(std::lround((o * 0.5 + 0.5) * 65535.0)); };
  const std::uint32_t code = q(x) | q(y) << 16;
  // (65535, 65535) and (65535, 0) both decode to -z; keep the first for "no normal".
  return code == kNoNormal ? 0x0000FFFFu : code;
}
inline Vec3 decodeNormal(std::uint32_t code)
{
  const double x = (code & 0xFFFF) / 65535.0 * 2 - 1;
  const double y = (code >> 16) / 65535.0 * 2 - 1;
  const double z = 1 - std::abs(x) - std::abs(y);
  if (z < 0)
  {
    return Vec3((1 - std::abs(y)) * (x >= 0 ? 1 : -1), (1 - std::abs(x)) * (y >= 0 ? 1 : -1), z);
  }
  return Vec3(x, y, z);
}

// Directed virtual pair entry; partner < 0: dead (unlinked lazily while walking).
// cost caches the unpenalised cost (as float); the entry and its mirror always hold the same.
struct VirtualEntry
{
  std::int32_t partner;
  float cost;
  std::int32_t next;
  std::int32_t mirror;
};

struct HeapEntry
{
  float key;
  std::int32_t v;
};
inline bool heapLess(const HeapEntry& a, const HeapEntry& b)
{
  return a.key < b.key || (a.key == b.key && a.v < b.v);
}

// The bulk working data, shared by the lanes (partitions) of the parallel phase.
struct SharedData
{
  std::size_t NV = 0, NF = 0;
  Vec3 Center = Vec3::Zero();
  std::vector<Vertex> V;
  std::vector<Face> F;
  std::vector<std::int32_t> HPos;
  std::vector<std::int32_t> SrcA, SrcB; // input point indices
  std::vector<std::int32_t> Orig;       // working vertex -> input point
  std::vector<float> SrcT;
  double CosMax = -2;
  std::vector<VirtualEntry> VE;
  std::vector<std::int32_t> VHead; // first virtual entry of each vertex, -1 none
};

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
    , Virtual(opt.virtualPairDistance > 0)
  {
  }
  Decimator(const Decimator&) = default;
  DecimateResult run();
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
    Quality
  };

  // ---- topology helpers
  template<class Fn>
  void walk(std::int32_t v, Fn&& fn)
  {
    std::int32_t prev = -1;
    std::int32_t c = V[v].head;
    while (c >= 0)
    {
      const std::int32_t n = nextOf(c);
      const std::int32_t f = c / 3;
      if (dead(f))
      {
        if (prev < 0)
        {
          V[v].head = n;
        }
        else
        {
          nextOf(prev) = n;
        }
      }
      else
      {
        fn(c, f, c - 3 * f);
        prev = c;
      }
      c = n;
    }
  }
  // walk(a, fa) and walk(b, fb) advanced in lockstep: the two corner lists are independent
  // chains of dependent loads, so stepping both at once overlaps their cache misses. Each fn
  // sees its own list in the order walk() gives.
  template<class FnA, class FnB>
  void walkTwo(std::int32_t a, FnA&& fa, std::int32_t b, FnB&& fb)
  {
    struct Chain
    {
      std::int32_t v, prev, c;
    };
    Chain ch[2] = { { a, -1, V[a].head }, { b, -1, V[b].head } };
    const auto step = [&](Chain& x, auto&& fn)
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
    };
    while (ch[0].c >= 0 && ch[1].c >= 0)
    {
      step(ch[0], fa);
      step(ch[1], fb);
    }
    while (ch[0].c >= 0)
    {
      step(ch[0], fa);
    }
    while (ch[1].c >= 0)
    {
      step(ch[1], fb);
    }
  }
  // Read-only walk (parallel init, no dead faces yet).
  template<class Fn>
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
  template<class Fn>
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
  template<class Fn>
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

  // ---- pair evaluation: cost (unpenalised) and key; symmetric in (a,b).
  double evalPair(std::int32_t a, std::int32_t b, Vec3& p, double* rawOut = nullptr) const
  {
    if (a > b)
    {
      std::swap(a, b);
    }
    const std::uint8_t fa = V[a].flags, fb = V[b].flags;
    const Quadric Q = sum(V[a].q, V[b].q);
    double raw;
    if (((fa & kLocked) && (fb & kLocked)) || ((fa | fb) & kFrozen))
    {
      if (rawOut)
      {
        *rawOut = kInf;
      }
      return kInf;
    }
    if (fa & kLocked)
    {
      p = V[a].p;
      raw = std::max(0.0, Q.eval(p));
    }
    else if (fb & kLocked)
    {
      p = V[b].p;
      raw = std::max(0.0, Q.eval(p));
    }
    else if (Opt.featureSnap && ((fa ^ fb) & kFeature))
    {
      p = (fa & kFeature) ? V[a].p : V[b].p;
      raw = std::max(0.0, Q.eval(p));
    }
    else
    {
      raw = optimalPlacement(Q, V[a].p, V[b].p, p);
    }
    if (rawOut)
    {
      *rawOut = raw;
    }
    if ((fa | fb) & kFeature)
    {
      return penalise(raw);
    }
    return raw;
  }
  // Queue key of the pair (a,b) from its cached unpenalised cost.
  float keyOf(float raw, std::int32_t a, std::int32_t b) const
  {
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
  double penalise(double raw) const
  {
    if (Opt.penalty == FeaturePenalty::Multiplicative)
    {
      return raw * Opt.featureWeight;
    }
    return raw + Penalty;
  }

  // ---- heap
  void heapSet(std::int32_t v, float key);
  void heapRemove(std::int32_t v);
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
  void computeQuadrics();
  void buildVirtualPairs();
  void virtualCosts();
  void initialCosts(bool buildQueue);
  void recompute(std::int32_t v);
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
  Reason check(std::int32_t u, std::int32_t w, const Vec3& p);
  void collapse(std::int32_t u, std::int32_t w, const Vec3& p);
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
      default:
        break;
    }
  }
  void buildOutput();
  bool collapseLoop(std::size_t target, bool report);
  int partitionCount(std::size_t target) const;
  void parallelPhase(std::size_t target, int P);
  void parallelRound(std::size_t target, int P, bool shifted, double fraction, float keyLimit);

  const TriangleMesh& In;
  const DecimateOptions& Opt;
  DecimateResult Res;

  std::size_t& NV;
  std::size_t& NF;
  Vec3& Center;
  std::vector<Vertex>& V;
  std::vector<Face>& F;
  std::vector<std::int32_t>& HPos;
  std::vector<std::int32_t>& SrcA;
  std::vector<std::int32_t>& SrcB;
  std::vector<std::int32_t>& Orig;
  std::vector<float>& SrcT;
  double& CosMax;
  std::vector<VirtualEntry>& VE;
  std::vector<std::int32_t>& VHead;
  // Virtual pairs on: serial only (no parallel phase), no link/topology checks (validated).
  const bool Virtual;
  // Additive penalty currently added to the key of a penalised pair. Owned by each lane of the
  // parallel phase (never shared between threads). With PenaltyReference::Current it only grows:
  // after every unpenalised collapse, once penaltyScale * CostEst passes it, it is set 25% above
  // (trackCost()), where CostEst is an exponential moving average (weight Alpha) of the raw cost
  // of the unpenalised collapses, starting at the input meanVertexCost. Heap keys of penalised pairs made with an
  // older Penalty are therefore lower bounds, re-keyed lazily when they reach the top.
  double Penalty = 0;
  double CostEst = 0;
  double Alpha = 0;
  bool Track = false;          // Additive + PenaltyReference::Current + a feature mask
  std::int32_t LastRekey = -1; // vertex re-keyed last, since the last collapse
  void trackCost(double raw)
  {
    CostEst += Alpha * (raw - CostEst);
    // The penalty moves in steps: when the tracked value passes it, it is set 25% above.
    // Raised after every collapse (the continuous ratchet), it left every penalised heap key
    // stale by a hair, and each was re-keyed when it reached the top, again after the next
    // collapse: 1.9M re-keys for 17k checks on the 412k-face Poisson mesh at 10%; stepped,
    // 0.12M and the decimation 2.6x faster. It is never below the continuous ratchet (at most
    // 25% above), so features are protected at least as much as before.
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
  std::vector<HeapEntry> H;
  // A lane of parallel round 2 stops before any pair keyed above this (see parallelPhase()).
  float KeyLimit = std::numeric_limits<float>::infinity();
  std::uint32_t Stamp = 0;
  std::size_t StatCheck = 0, StatRecompute = 0, StatRevalidate = 0, StatPop = 0, StatRekey = 0;
  std::size_t Blocked = 0;
  std::size_t SharedFaces = 0; // faces holding both ends of the pair last checked
  std::size_t LiveFaces = 0;
  std::size_t ProgStart = 0, ProgRemove = 0;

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

void Decimator::validateInput()
{
  if (In.points.empty() || In.triangles.empty())
  {
    throw Error("decimate: empty input mesh (" + std::to_string(In.points.size()) + " points, " +
      std::to_string(In.triangles.size()) + " triangles)");
  }
  if (In.points.size() >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
    In.triangles.size() * 3 >= static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    throw Error("decimate: mesh too large for 32-bit indices");
  }
  if (!allFinite(In.points))
  {
    throw Error("decimate: input has NaN or infinite coordinates");
  }
  const auto n = static_cast<std::int64_t>(In.points.size());
  for (std::size_t f = 0; f < In.triangles.size(); ++f)
  {
    for (int k = 0; k < 3; ++k)
    {
      const std::int64_t v = In.triangles[f][k];
      if (v < 0 || v >= n)
      {
        std::ostringstream s;
        s << "decimate: triangle " << f << " has point index " << v << " out of range [0," << n
          << ")";
        throw Error(s.str());
      }
    }
  }
  if (!Opt.featureMask.empty() && Opt.featureMask.size() != In.points.size())
  {
    throw Error("decimate: featureMask has " + std::to_string(Opt.featureMask.size()) +
      " entries, expected one per point (" + std::to_string(In.points.size()) + ")");
  }
  if (!Opt.lockedMask.empty() && Opt.lockedMask.size() != In.points.size())
  {
    throw Error("decimate: lockedMask has " + std::to_string(Opt.lockedMask.size()) +
      " entries, expected one per point (" + std::to_string(In.points.size()) + ")");
  }
  if (!(Opt.targetReduction >= 0 && Opt.targetReduction < 1))
  {
    throw Error("decimate: targetReduction must be in [0,1)");
  }
  if (!std::isfinite(Opt.virtualPairDistance))
  {
    throw Error("decimate: virtualPairDistance must be finite");
  }
  if (Opt.virtualPairDistance > 0 && (Opt.preventNonManifold || Opt.preserveTopology))
  {
    // The link condition rejects every pair that is not an edge and preserveTopology forbids
    // joining components, which is all virtual pairs do.
    throw Error("decimate: virtual pairs (virtualPairDistance > 0) join separate parts: turn off "
                "both preventNonManifold and preserveTopology to use them");
  }
  if (!(Opt.areaWeighting >= 0 && Opt.areaWeighting <= 1))
  {
    throw Error("decimate: areaWeighting must be in [0,1]");
  }
  if (!std::isfinite(Opt.penaltyScale) || !std::isfinite(Opt.featureWeight) ||
    !std::isfinite(Opt.boundaryWeight) || Opt.boundaryWeight < 0 || Opt.featureWeight < 0)
  {
    throw Error(
      "decimate: penaltyScale, featureWeight, boundaryWeight must be finite (weights >= 0)");
  }
}

inline std::uint64_t spreadBits(std::uint64_t x)
{
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

void Decimator::buildTopology()
{
  const std::size_t nIn = In.points.size();
  // Referenced points only.
  std::vector<std::int32_t> work(nIn, -1);
  for (const Tri& t : In.triangles)
  {
    if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
    {
      work[t[0]] = work[t[1]] = work[t[2]] = 0;
    }
  }
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInf), hi = -lo;
  std::size_t nRef = 0;
  for (std::size_t v = 0; v < nIn; ++v)
  {
    if (work[v] == 0)
    {
      lo = lo.cwiseMin(In.points[v]);
      hi = hi.cwiseMax(In.points[v]);
      ++nRef;
    }
  }
  if (nRef == 0)
  {
    throw Error("decimate: input has no non-degenerate triangle");
  }
  Center = 0.5 * (lo + hi);
  NV = nRef;

  // Working vertex order: Morton order of the positions (cache locality of the whole run);
  // ties by input index (the radix sort is stable and the points enter in index order), so the
  // order is deterministic.
  {
    Orig.resize(nRef);
    for (std::size_t v = 0, i = 0; v < nIn; ++v)
    {
      if (work[v] == 0)
      {
        Orig[i++] = static_cast<std::int32_t>(v);
      }
    }
    std::vector<std::uint64_t> key(nRef);
    const double ext = std::max((hi - lo).maxCoeff(), 1e-300);
    const double scale = 2097151.0 / ext;
    parallelFor(
      nRef,
      [&](std::size_t i)
      {
        const Vec3 q = (In.points[Orig[i]] - lo) * scale;
        key[i] = spreadBits(static_cast<std::uint64_t>(q.x())) |
          spreadBits(static_cast<std::uint64_t>(q.y())) << 1 |
          spreadBits(static_cast<std::uint64_t>(q.z())) << 2;
      },
      Opt.threads, 8192);
    radixSortByKey(key, Orig, Opt.threads);
    parallelFor(
      nRef, [&](std::size_t i) { work[Orig[i]] = static_cast<std::int32_t>(i); }, Opt.threads,
      8192);
  }

  // Faces (with a repeated index dropped: they carry no surface) in order of their smallest
  // working vertex, ties in input order: a stable sort of (smallest vertex << 32 | triangle),
  // by the high half only (dropped triangles get the largest key and end up last).
  {
    const std::size_t nt = In.triangles.size();
    ScratchVec<std::uint64_t> order(nt);
    std::vector<std::size_t> partKept(chunkCount(nt, 65536), 0);
    parallelChunks(
      nt, 65536,
      [&](std::size_t chunk, std::size_t b, std::size_t e)
      {
        std::size_t kept = 0;
        for (std::size_t i = b; i < e; ++i)
        {
          const Tri& t = In.triangles[i];
          std::uint64_t k = ~std::uint64_t(0);
          if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
          {
            const std::int32_t m = std::min(work[t[0]], std::min(work[t[1]], work[t[2]]));
            k = static_cast<std::uint64_t>(m) << 32 | i;
            ++kept;
          }
          order[i] = k;
        }
        partKept[chunk] = kept;
      },
      Opt.threads);
    NF = 0;
    for (std::size_t k : partKept)
    {
      NF += k;
    }
    radixSort(order, Opt.threads, 32);
    reserveHuge(F, NF);
    F.resize(NF);
    parallelFor(
      NF,
      [&](std::size_t f)
      {
        const Tri& t = In.triangles[order[f] & 0xFFFFFFFFu];
        for (int k = 0; k < 3; ++k)
        {
          F[f].v[k] = work[t[k]];
        }
      },
      Opt.threads, 8192);
  }
  std::vector<std::int32_t>().swap(work);
  // The input triangles are not read again: freeing them before the vertex records exist takes
  // them off the peak.
  if (ReleaseTriangles)
  {
    std::vector<Tri>().swap(*ReleaseTriangles);
#ifdef __GLIBC__
    // A block freed inside glibc's heap (not mmapped: the mmap threshold grows after earlier
    // large frees) stays resident until trimmed; measured in the VTK filter on the 1.485M mesh:
    // 145 instead of 136 bytes per input face at peak without this.
    malloc_trim(0);
#endif
  }

  LiveFaces = NF;
  reserveHuge(V, NV);
  V.resize(NV);
  SrcA.resize(NV);
  SrcB.resize(NV);
  SrcT.assign(NV, 0.f);
  const bool lockFeatures = Opt.penalty == FeaturePenalty::Lock;
  const int nt = resolveThreads(Opt.threads);
  // Corner lists in increasing corner order. Every thread owns a range of vertices and scans
  // all corners (a cheap sequential read) linking only its own, so no two threads write the
  // same list and the lists do not depend on the thread count.
  parallelChunks(
    NV, (NV + nt - 1) / nt,
    [&](std::size_t, std::size_t vb, std::size_t ve)
    {
      for (std::size_t v = vb; v < ve; ++v)
      {
        Vertex& x = V[v];
        x.head = -1;
        x.mark = 0;
        x.partner = -1;
        const std::int32_t o = Orig[v];
        x.p = In.points[o] - Center;
        std::uint8_t fl = 0;
        if (!Opt.lockedMask.empty() && Opt.lockedMask[o])
        {
          fl |= kLocked;
        }
        if (!Opt.featureMask.empty() && Opt.featureMask[o])
        {
          fl |= lockFeatures ? kLocked : kFeature;
        }
        x.flags = fl;
        SrcA[v] = SrcB[v] = o;
      }
      const auto b = static_cast<std::int32_t>(vb), e = static_cast<std::int32_t>(ve);
      for (std::size_t c = 3 * NF; c-- > 0;)
      {
        const std::int32_t v = corner(static_cast<std::int32_t>(c));
        if (v >= b && v < e)
        {
          nextOf(static_cast<std::int32_t>(c)) = V[v].head;
          V[v].head = static_cast<std::int32_t>(c);
        }
      }
    },
    nt);
  parallelFor(
    NF,
    [&](std::size_t f)
    {
      Face& fc = F[f];
      const Vec3& a = V[fc.v[0]].p;
      F[f].n0 = encodeNormal((V[fc.v[1]].p - a).cross(V[fc.v[2]].p - a));
    },
    Opt.threads, 8192);
  reserveHuge(HPos, NV);
  HPos.assign(NV, -1);
}

void Decimator::computeQuadrics()
{
  const bool boundary = Opt.boundaryConstraints && Opt.boundaryWeight > 0;
  const bool lockB = Opt.lockBoundary;
  // Face weight wA * area + wU (see DecimateOptions::areaWeighting); the mean area is summed
  // per chunk and the partial sums added in chunk order, so it does not depend on the threads.
  const std::size_t grain = 8192;
  std::vector<double> partArea(chunkCount(NF, grain), 0.0);
  parallelChunks(
    NF, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      double sum = 0;
      for (std::size_t f = b; f < e; ++f)
      {
        const Face& fc = F[f];
        const Vec3& p0 = V[fc.v[0]].p;
        sum += (V[fc.v[1]].p - p0).cross(V[fc.v[2]].p - p0).norm();
      }
      partArea[chunk] = 0.5 * sum;
    },
    Opt.threads);
  double areaSum = 0;
  for (double a : partArea)
  {
    areaSum += a;
  }
  const double wA = Opt.areaWeighting;
  const double wU = (1.0 - wA) * areaSum / static_cast<double>(NF);
  parallelChunks(
    NV, 4096,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, std::int32_t>> cnt; // (neighbour, face or -1 if >1)
      std::vector<std::int32_t> cntN;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        Quadric& Q = V[v].q;
        Q.setZero();
        cnt.clear();
        cntN.clear();
        walkConst(v,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            const Vec3& p0 = V[corner(3 * f)].p;
            const Vec3& p1 = V[corner(3 * f + 1)].p;
            const Vec3& p2 = V[corner(3 * f + 2)].p;
            const Vec3 c = (p1 - p0).cross(p2 - p0);
            const double len = c.norm();
            if (len > 0)
            {
              const Vec3 n = c / len;
              Q.addPlane(n, -n.dot(p0), wA * 0.5 * len + wU);
            }
            if (boundary || lockB)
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
          const Vec3 fn = (p1 - p0).cross(p2 - p0);
          const Vec3 ed = V[cnt[i].first].p - V[v].p;
          Vec3 bn = ed.cross(fn);
          const double bl = bn.norm();
          if (bl > 0)
          {
            bn /= bl;
            Q.addPlane(bn, -bn.dot(V[v].p), Opt.boundaryWeight * ed.squaredNorm());
          }
        }
        if (isBoundary)
        {
          V[v].flags |= kBoundary | (lockB ? kLocked : 0);
        }
      }
    },
    Opt.threads);
}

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
    s << "decimate: virtualPairDistance " << t << " gives more than "
      << kMaxVirtualPairsPerVertex << " candidate pairs per vertex on average (" << NV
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
              Vec3 p;
              double raw;
              evalPair(v, x, p, &raw);
              setVirtualCost(ve, static_cast<float>(raw));
            }
          });
      }
    },
    Opt.threads);
}

// buildQueue: also fill the global queue (not needed when the parallel phase runs first: its
// lanes build their own queues and the global one is rebuilt after it).
void Decimator::initialCosts(bool buildQueue)
{
  // 1. Unpenalised cost of every face edge: vertex v evaluates its pairs (v,x) with x > v once
  //    and writes them into the slots of all faces around v holding that edge (the slots of a
  //    pair are written by one vertex only, so the result does not depend on the threads).
  parallelChunks(
    NV, 2048,
    [&](std::size_t, std::size_t b, std::size_t e)
    {
      std::vector<std::pair<std::int32_t, float>> done;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        const auto v = static_cast<std::int32_t>(vi);
        done.clear();
        auto costTo = [&](std::int32_t x)
        {
          for (const auto& d : done)
          {
            if (d.first == x)
            {
              return d.second;
            }
          }
          Vec3 p;
          double raw;
          evalPair(v, x, p, &raw);
          done.emplace_back(x, static_cast<float>(raw));
          return done.back().second;
        };
        walkConst(v,
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          {
            Face& fc = F[f];
            const std::int32_t xn = fc.v[(k + 1) % 3], xp = fc.v[(k + 2) % 3];
            if (xn > v)
            {
              fc.cost[k] = costTo(xn);
            }
            if (xp > v)
            {
              fc.cost[(k + 2) % 3] = costTo(xp);
            }
          });
      }
    },
    Opt.threads);

  // 2. Mean vertex cost: mean over vertices of their cheapest incident pair (per-chunk partial
  //    sums added in chunk order: independent of the thread count).
  const std::size_t grain = 4096;
  std::vector<double> partSum(chunkCount(NV, grain), 0.0);
  std::vector<std::size_t> partCnt(partSum.size(), 0);
  parallelChunks(
    NV, grain,
    [&](std::size_t chunk, std::size_t b, std::size_t e)
    {
      double sum = 0;
      std::size_t cnt = 0;
      for (std::size_t vi = b; vi < e; ++vi)
      {
        float m = std::numeric_limits<float>::infinity();
        walkConst(static_cast<std::int32_t>(vi),
          [&](std::int32_t, std::int32_t f, std::int32_t k)
          { m = std::min(m, std::min(F[f].cost[k], F[f].cost[(k + 2) % 3])); });
        if (m < std::numeric_limits<float>::infinity())
        {
          sum += m;
          ++cnt;
        }
      }
      partSum[chunk] = sum;
      partCnt[chunk] = cnt;
    },
    Opt.threads);
  double s = 0;
  std::size_t n = 0;
  for (std::size_t c = 0; c < partSum.size(); ++c)
  {
    s += partSum[c];
    n += partCnt[c];
  }
  Res.meanVertexCost = n ? s / static_cast<double>(n) : 0.0;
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

  if (!buildQueue)
  {
    return;
  }
  // 3. Cheapest pair of every vertex.
  std::vector<float> best(NV);
  parallelFor(
    NV,
    [&](std::size_t vi)
    {
      const auto v = static_cast<std::int32_t>(vi);
      float bk = std::numeric_limits<float>::infinity();
      std::int32_t bp = -1;
      bestFromCache(v, bk, bp);
      best[v] = bk;
      V[v].partner = bp;
    },
    Opt.threads, 4096);

  H.clear();
  reserveHuge(H, NV);
  for (std::size_t v = 0; v < NV; ++v)
  {
    if (V[v].partner >= 0 && best[v] < std::numeric_limits<float>::infinity())
    {
      H.push_back({ best[v], static_cast<std::int32_t>(v) });
    }
    else
    {
      V[v].partner = -1;
    }
  }
  for (std::size_t i = 0; i < H.size(); ++i)
  {
    HPos[H[i].v] = static_cast<std::int32_t>(i);
  }
  for (std::size_t i = H.size() / 4 + 1; i-- > 0;)
  {
    siftDown(i);
  }
}

// Recomputes every cached face-edge cost and the queue (after pairs were blocked).
// onlyBlocked: only the slots holding inf (blocked pairs, pairs with a frozen end) are
// re-evaluated. Every other slot already holds what evalPair gives now, because a collapse
// re-evaluates all pairs of the merged vertex and no other pair's quadrics, positions or flags
// change; so the result is the same as a full refresh, at a fraction of the cost.
void Decimator::refreshAllCosts(bool onlyBlocked)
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
        Vec3 p;
        double raw;
        evalPair(fc.v[k], fc.v[(k + 1) % 3], p, &raw);
        fc.cost[k] = static_cast<float>(raw);
      }
    },
    Opt.threads, 4096);
  if (Virtual)
  {
    virtualCosts();
  }
  std::vector<float> best(NV, std::numeric_limits<float>::infinity());
  parallelFor(
    NV,
    [&](std::size_t vi)
    {
      const auto v = static_cast<std::int32_t>(vi);
      V[v].partner = -1;
      if (V[v].flags & kDead)
      {
        return;
      }
      float bk = std::numeric_limits<float>::infinity();
      std::int32_t bp = -1;
      bestFromCache(v, bk, bp);
      best[v] = bk;
      V[v].partner = bp;
    },
    Opt.threads, 4096);
  H.clear();
  std::fill(HPos.begin(), HPos.end(), -1);
  for (std::size_t v = 0; v < NV; ++v)
  {
    if (V[v].partner >= 0 && best[v] < std::numeric_limits<float>::infinity())
    {
      HPos[v] = static_cast<std::int32_t>(H.size());
      H.push_back({ best[v], static_cast<std::int32_t>(v) });
    }
    else
    {
      V[v].partner = -1;
    }
  }
  for (std::size_t i = H.size() / 4 + 1; i-- > 0;)
  {
    siftDown(i);
  }
}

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

// Cheapest pair of v from the cached face-edge costs (ties: lower vertex index).
void Decimator::bestFromCache(std::int32_t v, float& bk, std::int32_t& bp) const
{
  walkConst(v,
    [&](std::int32_t, std::int32_t f, std::int32_t k) { considerCorner(v, F[f], k, bk, bp); });
  if (Virtual)
  {
    walkVirtualConst(
      v, [&](std::int32_t e, std::int32_t x) { considerVirtual(v, e, x, bk, bp); });
  }
}

// Full re-evaluation of the cheapest pair of v (from the cache).
void Decimator::recompute(std::int32_t v)
{
  ++StatRecompute;
  float best = std::numeric_limits<float>::infinity();
  std::int32_t bp = -1;
  walk(v, [&](std::int32_t, std::int32_t f, std::int32_t k) // also unlinks dead corners
    { considerCorner(v, F[f], k, best, bp); });
  if (Virtual)
  {
    walkVirtual(
      v, [&](std::int32_t e, std::int32_t x) { considerVirtual(v, e, x, best, bp); });
  }
  V[v].partner = bp;
  if (bp >= 0 && best < std::numeric_limits<float>::infinity())
  {
    heapSet(v, best);
  }
  else
  {
    V[v].partner = -1;
    heapRemove(v);
  }
}

// Safety checks of collapsing u and w into a vertex at p. Fills RU, RW, Nbrs.
Decimator::Reason Decimator::check(std::int32_t u, std::int32_t w, const Vec3& p)
{
  ++StatCheck;
  RU.clear();
  RW.clear();
  Nbrs.clear();
  TailU = -1;
  if (V[w].head >= 0)
  {
    __builtin_prefetch(&F[V[w].head / 3]);
  }
  // The walks prefetch the neighbour records (memory-level parallelism for the marking below).
  TailW = -1;
  walkTwo(
    u,
    [&](std::int32_t c, std::int32_t f, std::int32_t k)
    {
      RU.push_back({ f, k });
      TailU = c;
      __builtin_prefetch(&V[F[f].v[(k + 1) % 3]]);
      __builtin_prefetch(&V[F[f].v[(k + 2) % 3]]);
    },
    w,
    [&](std::int32_t c, std::int32_t f, std::int32_t k)
    {
      RW.push_back({ f, k });
      TailW = c;
      __builtin_prefetch(&V[F[f].v[(k + 1) % 3]]);
      __builtin_prefetch(&V[F[f].v[(k + 2) % 3]]);
    });
  const std::uint32_t s = newStamp(3); // s: N(u) only, s+1: both, s+2: N(w) only
  std::size_t nu = 0, nw = 0, common = 0, shared = 0;
  std::int32_t opp[2] = { -1, -1 };
  std::size_t nOpp = 0;
  bool oppDistinct = true;
  for (const RingFace& r : RU)
  {
    const std::int32_t a = corner(3 * r.f + (r.k + 1) % 3);
    const std::int32_t b = corner(3 * r.f + (r.k + 2) % 3);
    if (a == w || b == w)
    {
      const std::int32_t o = a == w ? b : a;
      if (nOpp < 2)
      {
        opp[nOpp] = o;
      }
      if (nOpp == 1 && opp[0] == o)
      {
        oppDistinct = false;
      }
      ++nOpp;
      ++shared;
    }
    for (std::int32_t x : { a, b })
    {
      if (V[x].mark != s)
      {
        V[x].mark = s;
        ++nu;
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
          ++nw;
          ++common;
        }
      }
      else if (V[x].mark != s + 1 && V[x].mark != s + 2)
      {
        V[x].mark = s + 2;
        ++nw;
        if (x != u)
        {
          Nbrs.push_back(x);
        }
      }
    }
  }
  if (shared == 0 && !Virtual)
  {
    return Link; // not an edge any more (cannot happen with consistent bookkeeping)
  }
  SharedFaces = shared;
  const bool uBoundary = nu != RU.size();
  const bool wBoundary = nw != RW.size();
  if (Opt.preventNonManifold)
  {
    if (shared > 2 || !oppDistinct)
    {
      return Link;
    }
    if (common != shared)
    {
      return Link;
    }
    if (uBoundary && wBoundary && shared != 1)
    {
      return Link;
    }
  }
  if (Opt.preserveTopology)
  {
    const std::size_t remaining = RU.size() + RW.size() - 2 * shared;
    if (remaining == 0)
    {
      return Topology;
    }
    if (!uBoundary && !wBoundary && remaining < 3)
    {
      return Topology;
    }
    if (shared == 1)
    {
      // Opposite vertex whose only face is the one removed: a triangle loop would vanish.
      std::size_t faces = 0;
      walk(opp[0], [&](std::int32_t, std::int32_t, std::int32_t) { ++faces; });
      if (faces <= 1)
      {
        return Topology;
      }
    }
  }
  const bool normals = Opt.maxNormalDeviationDeg > 0;
  const bool quality = Opt.minTriangleQuality > 0;
  double qNewMin = kInf;
  if (normals || quality)
  {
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
        const Vec3 nOld = (pa - pc).cross(pb - pc);
        const Vec3 nNew = (pa - p).cross(pb - p);
        const double lNew2 = nNew.squaredNorm();
        // A face of zero area in the input (Poisson meshes have a few hundred) has no normal to
        // keep: comparing against it rejected every collapse around it, so such faces survived
        // to the output. They are exempt; the collapses that remove them are then allowed.
        const double lOld2 = nOld.squaredNorm();
        const bool oldDegenerate =
          lOld2 <= 1e-12 * (pa - pc).squaredNorm() * (pb - pc).squaredNorm();
        if (normals && !oldDegenerate)
        {
          const double dot = nOld.dot(nNew);
          if (lNew2 <= 1e-24 * lOld2 || dot <= 0 || dot * dot < CosMax * CosMax * lOld2 * lNew2)
          {
            return Normal;
          }
        }
        if (normals && F[r.f].n0 != kNoNormal && nNew.dot(decodeNormal(F[r.f].n0)) <= 0)
        {
          return Normal;
        }
        if (quality)
        {
          qNewMin = std::min(qNewMin, triQuality(p, pa, pb, std::sqrt(lNew2)));
        }
      }
    }
  }
  if (quality && qNewMin < Opt.minTriangleQuality)
  {
    // Reject only if the new worst triangle is worse than the worst one it replaces.
    double qOldMin = kInf;
    for (const RingFace& r : RU)
    {
      const Vec3& pc = V[corner(3 * r.f + r.k)].p;
      const Vec3& pa = V[corner(3 * r.f + (r.k + 1) % 3)].p;
      const Vec3& pb = V[corner(3 * r.f + (r.k + 2) % 3)].p;
      qOldMin = std::min(qOldMin, triQuality(pc, pa, pb, (pa - pc).cross(pb - pc).norm()));
    }
    for (const RingFace& r : RW)
    {
      const Vec3& pc = V[corner(3 * r.f + r.k)].p;
      const Vec3& pa = V[corner(3 * r.f + (r.k + 1) % 3)].p;
      const Vec3& pb = V[corner(3 * r.f + (r.k + 2) % 3)].p;
      qOldMin = std::min(qOldMin, triQuality(pc, pa, pb, (pa - pc).cross(pb - pc).norm()));
    }
    if (qNewMin < qOldMin)
    {
      return Quality;
    }
  }
  return Ok;
}

void Decimator::collapse(std::int32_t u, std::int32_t w, const Vec3& p)
{
  // Relabel w's corners (the shared faces, which contain u, are killed instead) and splice its
  // list onto u's. (RW is the live ring of w and TailW the last corner of its list, see check().)
  for (const RingFace& r : RW)
  {
    Face& fc = F[r.f];
    if (fc.v[(r.k + 1) % 3] == u || fc.v[(r.k + 2) % 3] == u)
    {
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
  V[u].q.add(V[w].q);
  V[u].flags |= V[w].flags & (kFeature | kBoundary | kLocked);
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
    Vec3 q;
    double raw;
    evalPair(u, x, q, &raw);
    NbrRaw[i] = static_cast<float>(raw);
    if (HPos[x] >= 0)
    {
      __builtin_prefetch(&H[HPos[x]]);
    }
    V[x].mark = base + i;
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
        Vec3 q;
        double raw;
        evalPair(u, x, q, &raw);
        setVirtualCost(e, static_cast<float>(raw));
        VNbrs.push_back(x);
        VNbrRaw.push_back(static_cast<float>(raw));
      });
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
  V[u].partner = bp;
  if (bp >= 0 && best < std::numeric_limits<float>::infinity())
  {
    heapSet(u, best);
  }
  else
  {
    V[u].partner = -1;
    heapRemove(u);
  }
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

void Decimator::buildOutput()
{
  std::vector<std::int32_t> map(NV, -1);
  for (std::size_t f = 0; f < NF; ++f)
  {
    if (dead(f))
    {
      continue;
    }
    for (int k = 0; k < 3; ++k)
    {
      map[corner(3 * f + k)] = 0;
    }
  }
  // Output points in the order of the input index of their working vertex.
  std::int32_t n = 0;
  {
    std::vector<std::int32_t> inv(In.points.size(), -1);
    for (std::size_t v = 0; v < NV; ++v)
    {
      inv[Orig[v]] = static_cast<std::int32_t>(v);
    }
    for (const std::int32_t v : inv)
    {
      if (v >= 0 && map[v] == 0)
      {
        map[v] = n++;
      }
    }
  }
  TriangleMesh& out = Res.mesh;
  out.points.resize(n);
  Res.sourceA.resize(n);
  Res.sourceB.resize(n);
  Res.sourceT.resize(n);
  for (std::size_t v = 0; v < NV; ++v)
  {
    const std::int32_t i = map[v];
    if (i < 0)
    {
      continue;
    }
    const bool original = SrcA[v] == SrcB[v] && SrcT[v] == 0.f;
    out.points[i] = original ? In.points[SrcA[v]] : Vec3(V[v].p + Center);
    Res.sourceA[i] = SrcA[v];
    Res.sourceB[i] = SrcB[v];
    Res.sourceT[i] = SrcT[v];
  }
  out.triangles.clear();
  out.triangles.reserve(LiveFaces);
  for (std::size_t f = 0; f < NF; ++f)
  {
    if (dead(f))
    {
      continue;
    }
    const Tri t{ map[corner(3 * f)], map[corner(3 * f + 1)], map[corner(3 * f + 2)] };
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
    {
      continue;
    }
    out.triangles.push_back(t);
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
    if (Opt.maxError >= 0 && top.key > Opt.maxError)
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
      recompute(u);
      continue;
    }
    const bool penalised = ((V[u].flags | V[w].flags) & kFeature) != 0;
    if (Track && penalised && u != LastRekey &&
      keyOf(static_cast<float>(raw), u, w) > top.key)
    {
      // Stale key (the penalty grew since it was made): bring u up to date (its cheapest pair
      // may now be another one) and pop again. Unpenalised pairs never take this branch.
      LastRekey = u;
      ++StatRekey;
      recompute(u);
      continue;
    }
    const Reason r = check(u, w, p);
    if (r != Ok)
    {
      // Block the pair until the faces holding it are refreshed (a collapse next to it or the
      // next refresh pass), then both ends take their next cheapest pair.
      countReject(r);
      for (const RingFace& rf : RU)
      {
        Face& fc = F[rf.f];
        if (fc.v[(rf.k + 1) % 3] == w)
        {
          fc.cost[rf.k] = std::numeric_limits<float>::infinity();
        }
        else if (fc.v[(rf.k + 2) % 3] == w)
        {
          fc.cost[(rf.k + 2) % 3] = std::numeric_limits<float>::infinity();
        }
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

// Number of ranges of the parallel phase; <= 1: no parallel phase.
int Decimator::partitionCount(std::size_t target) const
{
  int P = Opt.partitions;
  if (P < 0)
  {
    // At least 8 ranges, and no more than 50,000 faces a range: small lanes keep their heap
    // and rings in cache. 1.485M-face mesh, 2 threads, area weighting 0.5, parallel phase +
    // serial pass at 10% (mean distance, % of the diagonal, 10% / 3%): 16 ranges 1.49-1.80 s
    // (0.002932 / 0.005633), 32 ranges 1.10-1.50 s (0.002935 / 0.005627), 64 ranges 1.22 s
    // but 0.002943 / 0.005655 (the borders grow the serial pass and cost quality); purely
    // serial (1) 0.002928 / 0.005625.
    // 412k-face mesh: 8 ranges 0.29 s, 16 ranges 0.24-0.25 s (mean 0.003530 / 0.008215 vs
    // 0.003530 / 0.008171).
    P = 1;
    if (NF >= 200000)
    {
      P = 8;
      while (NF / static_cast<std::size_t>(P) > 50000)
      {
        P *= 2;
      }
    }
  }
  if (P <= 1 || NV < static_cast<std::size_t>(P) * 64 || LiveFaces <= target || Virtual)
  {
    return 1;
  }
  return P;
}

// Parallel phase: the working vertices (in Morton order) are cut into P fixed ranges; faces with
// vertices in two ranges freeze their vertices; each range is decimated by its own lane (own heap,
// same rules) to 90% of its share of the reduction. P does not depend on the thread count, so
// neither does the result. The serial greedy pass then finishes globally, borders included.
void Decimator::parallelPhase(std::size_t target, int P)
{
  if (P <= 1)
  {
    return;
  }
  // Round 1 removes 90% of the reduction with the borders frozen. Those borders are a serial
  // bottleneck if left to the global pass, so round 2 cuts the vertex order half a range
  // further (the old borders now lie inside the ranges) and does the cheap pairs there (below
  // the threshold computed next); the serial pass finishes the rest, new borders included.
  parallelRound(target, P, false, 0.9, std::numeric_limits<float>::infinity());
  if (LiveFaces <= target || H.empty())
  {
    return;
  }
  // Round 2 must not impose a share on every range (a flat range should give more than a
  // curved one, which is what the global order decides): its lanes only do the pairs cheaper
  // than the key of rank (collapses still needed) in the current queue, i.e. pairs the global
  // pass would have done soon anyway, and at most their share.
  std::vector<float> keys(H.size());
  for (std::size_t i = 0; i < H.size(); ++i)
  {
    keys[i] = H[i].key;
  }
  const std::size_t rank = std::min(keys.size() - 1, (LiveFaces - target) / 2);
  std::nth_element(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(rank), keys.end());
  parallelRound(target, P, true, 1.0, keys[rank]);
}

void Decimator::parallelRound(
  std::size_t target, int P, bool shifted, double fraction, float keyLimit)
{
  const std::int64_t n = static_cast<std::int64_t>(NV);
  const std::int64_t shift = shifted ? n / (2 * P) : 0;
  const auto part = [&](std::int32_t v)
  { return static_cast<int>(((static_cast<std::int64_t>(v) + shift) % n) * P / n); };
  std::vector<std::size_t> interior(P, 0);
  for (std::size_t f = 0; f < NF; ++f)
  {
    const Face& fc = F[f];
    if (fc.v[0] < 0)
    {
      continue;
    }
    const int p0 = part(fc.v[0]);
    if (p0 == part(fc.v[1]) && p0 == part(fc.v[2]))
    {
      ++interior[p0];
    }
    else
    {
      for (int k = 0; k < 3; ++k)
      {
        V[fc.v[k]].flags |= kFrozen;
      }
    }
  }
  H.clear();
  std::fill(HPos.begin(), HPos.end(), -1);
  const double keep = static_cast<double>(target) / static_cast<double>(LiveFaces);
  struct LaneOut
  {
    std::size_t removed = 0, collapses = 0, link = 0, topo = 0, normal = 0, quality = 0;
    std::uint32_t stamp = 0;
    double penalty = 0, costEst = 0;
  };
  std::vector<LaneOut> out(P);
  parallelChunks(
    static_cast<std::size_t>(P), 1,
    [&](std::size_t c, std::size_t, std::size_t)
    {
      Decimator lane(*this);
      lane.Res = DecimateResult{};
      lane.LiveFaces = interior[c];
      // The vertices with part(v) == c: [vb, ve) in the shifted order, taken modulo NV.
      const std::size_t vb = (c * NV + P - 1) / P, ve = ((c + 1) * NV + P - 1) / P;
      for (std::size_t si = vb; si < ve; ++si)
      {
        const auto v =
          static_cast<std::int32_t>((static_cast<std::int64_t>(si) - shift + n) % n);
        if (V[v].flags & (kDead | kFrozen))
        {
          continue;
        }
        float bk = std::numeric_limits<float>::infinity();
        std::int32_t bp = -1;
        bestFromCache(v, bk, bp);
        V[v].partner = bp;
        if (bp >= 0 && bk < std::numeric_limits<float>::infinity())
        {
          HPos[v] = static_cast<std::int32_t>(lane.H.size());
          lane.H.push_back({ bk, v });
        }
        else
        {
          V[v].partner = -1;
        }
      }
      for (std::size_t i = lane.H.size() / 4 + 1; i-- > 0;)
      {
        lane.siftDown(i);
      }
      const double share = static_cast<double>(interior[c]) * (1.0 - keep);
      const std::size_t goal = interior[c] - static_cast<std::size_t>(fraction * share);
      lane.KeyLimit = keyLimit;
      lane.collapseLoop(goal, false);
      for (const HeapEntry& e : lane.H)
      {
        HPos[e.v] = -1;
      }
      LaneOut& o = out[c];
      o.removed = interior[c] - lane.LiveFaces;
      o.collapses = lane.Res.collapses;
      o.link = lane.Res.rejectedLink;
      o.topo = lane.Res.rejectedTopology;
      o.normal = lane.Res.rejectedNormal;
      o.quality = lane.Res.rejectedQuality;
      o.stamp = lane.Stamp;
      o.penalty = lane.Penalty;
      o.costEst = lane.CostEst;
    },
    Opt.threads);
  // Each lane tracked its own penalty; the serial pass starts from their maximum (taken in lane
  // order, independent of the scheduling). refreshAllCosts() re-keys every pair with it.
  for (const LaneOut& o : out)
  {
    Penalty = std::max(Penalty, o.penalty);
    CostEst = std::max(CostEst, o.costEst);
    LiveFaces -= o.removed;
    Res.collapses += o.collapses;
    Res.rejectedLink += o.link;
    Res.rejectedTopology += o.topo;
    Res.rejectedNormal += o.normal;
    Res.rejectedQuality += o.quality;
    Stamp = std::max(Stamp, o.stamp);
  }
  for (Vertex& x : V)
  {
    x.flags &= static_cast<std::uint8_t>(~kFrozen);
  }
  refreshAllCosts(true);
}

DecimateResult Decimator::run()
{
  const auto tStart = std::chrono::steady_clock::now();
  validateInput();
  reportProgress(Opt.progress, 0.0);
  const std::size_t inputTriangles = In.triangles.size();
  buildTopology();
  if (Opt.maxNormalDeviationDeg > 0)
  {
    CosMax = std::cos(std::min(180.0, Opt.maxNormalDeviationDeg) * M_PI / 180.0);
  }
  const auto tTopo = std::chrono::steady_clock::now();
  computeQuadrics();
  if (Virtual)
  {
    buildVirtualPairs();
  }
  std::size_t target;
  if (Opt.targetFaces >= 0)
  {
    target = static_cast<std::size_t>(Opt.targetFaces);
  }
  else
  {
    target = static_cast<std::size_t>(
      std::ceil(static_cast<double>(inputTriangles) * (1.0 - Opt.targetReduction)));
  }
  const int partitions = partitionCount(target);
  reportProgress(Opt.progress, 0.05);
  initialCosts(partitions <= 1);
  reportProgress(Opt.progress, 0.1);
  const auto tInit = std::chrono::steady_clock::now();

  ProgRemove = LiveFaces > target ? LiveFaces - target : 0;
  ProgStart = LiveFaces;
  bool stoppedByError = false;
  parallelPhase(target, partitions);
  const auto tPar = std::chrono::steady_clock::now();
  reportProgress(Opt.progress,
    0.1 +
      0.85 *
        (ProgRemove ? double(ProgStart - std::min(ProgStart, LiveFaces)) / double(ProgRemove)
                    : 1.0));
  for (int pass = 0;; ++pass)
  {
    const std::size_t collapsesBefore = Res.collapses;
    Blocked = 0;
    stoppedByError = collapseLoop(target, true);
    // Queue exhausted with pairs blocked: refresh every cost and retry, while it helps.
    if (LiveFaces <= target || stoppedByError || Blocked == 0 ||
      (pass > 0 && Res.collapses == collapsesBefore) || pass >= 8)
    {
      break;
    }
    refreshAllCosts();
    ++Res.refreshPasses;
  }
  Res.targetNotReached = LiveFaces > target;
  Res.additivePenalty = Penalty;
  const auto tLoop = std::chrono::steady_clock::now();
  buildOutput();
  if (std::getenv("UM_DECIMATE_STATS"))
  {
    const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
    std::fprintf(stderr,
      "time: topology %.3f init %.3f parallel phase %.3f serial loop %.3f output %.3f s\n",
      sec(tStart, tTopo), sec(tTopo, tInit), sec(tInit, tPar), sec(tPar, tLoop),
      sec(tLoop, std::chrono::steady_clock::now()));
    std::fprintf(stderr,
      "checks %zu recomputes %zu revalidates %zu pops %zu rekeys %zu penalty %g (input %g)\n",
      StatCheck, StatRecompute, StatRevalidate, StatPop, StatRekey, Penalty,
      Opt.penaltyScale * Res.meanVertexCost);
    if (Virtual)
    {
      std::fprintf(stderr, "virtual pairs %zu, virtual contractions %zu\n", Res.virtualPairs,
        Res.virtualCollapses);
    }
  }
  reportProgress(Opt.progress, 1.0);
  return std::move(Res);
}
} // namespace

DecimateResult decimate(const TriangleMesh& input, const DecimateOptions& options)
{
  SharedData shared;
  Decimator d(input, options, shared);
  return d.run();
}

DecimateResult decimate(TriangleMesh&& input, const DecimateOptions& options)
{
  SharedData shared;
  Decimator d(input, options, shared);
  d.ReleaseTriangles = &input.triangles;
  return d.run();
}
} // namespace um
