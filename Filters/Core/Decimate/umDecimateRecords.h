// Working records of the decimator (vertex, face, virtual pair, heap entry) and the data the
// lanes of the parallel phase share. Internal to um_decimate (see umDecimate.h).
#pragma once

#include "umTypes.h"
#include "umDecimateQuadric.h"
#include "umScratchVector.h"

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace um
{
namespace detail
{
constexpr std::uint8_t kLocked = 1;
constexpr std::uint8_t kFeature = 2;
constexpr std::uint8_t kDead = 4;
constexpr std::uint8_t kBoundary = 8;
// Border vertex of a partition during the parallel phase: no pair touching it is collapsible.
constexpr std::uint8_t kFrozen = 16;
// FeaturePenalty::Lines: a vertex with two feature edges (kLine) or another number (kCorner,
// also kLocked).
constexpr std::uint8_t kLine = 32;
constexpr std::uint8_t kCorner = 64;
constexpr std::uint8_t kOnLine = kLine | kCorner;
// A corner whose kLocked comes from the lines alone (not lockedMask, lockBoundary): what
// Decimator::releaseLines() unlocks.
constexpr std::uint8_t kLineLock = 128;
constexpr double kPenaltyStep = 1.25; // see trackCost()
// Memory cap of the virtual pairs: candidate pairs per working vertex, on average (32 bytes per
// pair, so at most 512 bytes per vertex).
constexpr std::size_t kMaxVirtualPairsPerVertex = 16;

// x |= m, atomically (relaxed): for flags that several threads may set at once.
inline void atomicOr(std::uint8_t& x, std::uint8_t m)
{
#if defined(__GNUC__) || defined(__clang__)
  __atomic_fetch_or(&x, m, __ATOMIC_RELAXED);
#else
  reinterpret_cast<std::atomic<std::uint8_t>&>(x).fetch_or(m, std::memory_order_relaxed);
#endif
}

// x = m, atomically (relaxed): for a value that several threads may store at once.
inline void relaxedStore(std::int32_t& x, std::int32_t m)
{
#if defined(__GNUC__) || defined(__clang__)
  __atomic_store_n(&x, m, __ATOMIC_RELAXED);
#else
  reinterpret_cast<std::atomic<std::int32_t>&>(x).store(m, std::memory_order_relaxed);
#endif
}

// The bits of a float as an int32 and back: for non-negative floats (+inf included) the
// integers order as the floats do.
inline std::int32_t floatBits(float f)
{
  std::int32_t i;
  std::memcpy(&i, &f, sizeof i);
  return i;
}
inline float bitsFloat(std::int32_t i)
{
  float f;
  std::memcpy(&f, &i, sizeof f);
  return f;
}

// x = min(x, m), atomically (relaxed); a min gives the same whatever order the threads apply it.
inline void atomicMin(std::int32_t& x, std::int32_t m)
{
#if defined(__GNUC__) || defined(__clang__)
  std::int32_t cur = __atomic_load_n(&x, __ATOMIC_RELAXED);
  while (
    m < cur && !__atomic_compare_exchange_n(&x, &cur, m, true, __ATOMIC_RELAXED, __ATOMIC_RELAXED))
  {
  }
#else
  auto& a = reinterpret_cast<std::atomic<std::int32_t>&>(x);
  std::int32_t cur = a.load(std::memory_order_relaxed);
  while (m < cur && !a.compare_exchange_weak(cur, m, std::memory_order_relaxed))
  {
  }
#endif
}

// Per-vertex working data, interleaved for cache locality (a pair evaluation touches only the
// records of its two vertices).
// 128 bytes, cache-line aligned: the first line holds what ring walks read of a neighbour
// (position, list head, mark, partner, flags).
struct alignas(64) Vertex
{
  // No zeroing on construction (ScratchVec leaves it uninitialised anyway): buildTopology()
  // sets every field in a parallel loop (and computeQuadrics() the quadric), which is also
  // where the pages are first touched.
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
// The direction encoded by encodeNormal(), scaled by 65535/2 (the octahedral grid in integer
// steps, so every step is exact and there is no division): for sign tests, where the scale does
// not matter.
inline Vec3 decodeNormalDirection(std::uint32_t code)
{
  constexpr double h = 32767.5;
  const double x = static_cast<double>(code & 0xFFFF) - h;
  const double y = static_cast<double>(code >> 16) - h;
  const double z = h - std::abs(x) - std::abs(y);
  if (z < 0)
  {
    return Vec3((h - std::abs(y)) * (x >= 0 ? 1 : -1), (h - std::abs(x)) * (y >= 0 ? 1 : -1), z);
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
  // Scratch vectors: no zero-fill on resize, huge pages (umScratchVector.h); the collapse loop
  // reads vertex and face records at random, so TLB misses matter too.
  ScratchVec<Vertex> V;
  ScratchVec<Face> F;
  ScratchVec<std::int32_t> HPos;
  ScratchVec<std::int32_t> SrcA, SrcB; // input point indices
  ScratchVec<std::int32_t> Orig;       // working vertex -> input point
  ScratchVec<float> SrcT;
  double CosMax = -2;
  std::vector<VirtualEntry> VE;
  std::vector<std::int32_t> VHead; // first virtual entry of each vertex, -1 none
  // FeaturePenalty::Lines only (else empty): bit k of FE[f] marks the edge (v[k], v[k+1]) of
  // face f as a feature edge; both faces of an edge carry it, and relabelling a face on
  // collapse carries it to the survivor.
  std::vector<std::uint8_t> FE;
  // DecimateCost::LindstromTurk only (else empty): per face, from the current positions, its
  // cross product n, L = n . p0 and the sum of its corner positions (refreshed around the
  // survivor of each collapse), so that gathering a region reads the faces, not their vertices.
  struct LtFace
  {
    Vec3 n;
    double L;
    Vec3 s;
  };
  std::vector<LtFace> LF;
  // DecimateOptions::fitIterations > 0 only (else empty): the referenced input points, in the
  // working (Morton) order, the samples of the final fit (umDecimateFit.h).
  std::vector<std::int32_t> FitSamples;
  // ... and with fitNormalWeight > 0 the input's (area-weighted) unit vertex normals there, zero
  // on creases.
  std::vector<Vec3> FitNormals;
};
} // namespace detail
} // namespace um
