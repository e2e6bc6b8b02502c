// Internal to TriangleBVH (umTriangleBVH.h): the build-time triangle references and float
// boxes, the SAH binning arithmetic and the node splitters shared by
//   umTriangleBVHBuild.cxx  input checks, the construction (serial top, parallel subtrees),
//                           the slot and vertex layout
//   umTriangleBVHSplit.cxx  node splitting: binned SAH (object median fallback), Morton codes
//   umTriangleBVHQuery.cxx  the closest-point traversal and the query variants
// The small helpers are inline: they run once per triangle per level of the build.
#pragma once

#include "umTriangleBVH.h"

#include <algorithm>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

namespace um
{
namespace detail
{
namespace bvh
{
constexpr int kBins = 16;
constexpr int kSahDepthLimit = 40; // beyond this depth: object-median splits (bounded depth)
constexpr int kParallelDepth = 4;  // subtrees rooted at this depth are built in parallel
constexpr int kMaxStack = 128;
constexpr float kInf = std::numeric_limits<float>::infinity();

inline float roundDown(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x)
  {
    f = std::nextafter(f, -kInf);
  }
  return f;
}

inline float roundUp(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x)
  {
    f = std::nextafter(f, kInf);
  }
  return f;
}

/// Float box (4 lanes, the 4th unused); triangle boxes are rounded outward from the double
/// coordinates, unions are exact.
struct alignas(16) FBox
{
  float Lo[4] = { kInf, kInf, kInf, kInf };
  float Hi[4] = { -kInf, -kInf, -kInf, -kInf };
  void grow(const FBox& b)
  {
#ifdef __SSE2__
    _mm_store_ps(Lo, _mm_min_ps(_mm_load_ps(Lo), _mm_load_ps(b.Lo)));
    _mm_store_ps(Hi, _mm_max_ps(_mm_load_ps(Hi), _mm_load_ps(b.Hi)));
#else
    for (int k = 0; k < 3; ++k)
    {
      Lo[k] = std::min(Lo[k], b.Lo[k]);
      Hi[k] = std::max(Hi[k], b.Hi[k]);
    }
#endif
  }
  /// p: 16-byte aligned, 4 floats (the 4th ignored)
  void grow(const float* p)
  {
#ifdef __SSE2__
    const __m128 v = _mm_load_ps(p);
    _mm_store_ps(Lo, _mm_min_ps(_mm_load_ps(Lo), v));
    _mm_store_ps(Hi, _mm_max_ps(_mm_load_ps(Hi), v));
#else
    for (int k = 0; k < 3; ++k)
    {
      Lo[k] = std::min(Lo[k], p[k]);
      Hi[k] = std::max(Hi[k], p[k]);
    }
#endif
  }
  double halfArea() const
  {
    const double dx = static_cast<double>(Hi[0]) - Lo[0];
    const double dy = static_cast<double>(Hi[1]) - Lo[1];
    const double dz = static_cast<double>(Hi[2]) - Lo[2];
    if (!(dx >= 0.0))
    {
      return 0.0; // empty
    }
    return dx * dy + dy * dz + dz * dx;
  }
};

/// A triangle during the build: its box, with its index in the unused 4th lane of Box.Lo (a
/// bit copy). Moved, not indexed, so every pass over a node's range is sequential in memory.
/// 32 bytes. Its centroid is the centre of the box, computed on the fly.
struct alignas(16) Ref
{
  FBox Box;
  std::uint32_t id() const
  {
    std::uint32_t v;
    std::memcpy(&v, &Box.Lo[3], sizeof v);
    return v;
  }
  void setId(std::uint32_t v) { std::memcpy(&Box.Lo[3], &v, sizeof v); }
  /// centre of the box in out[0..2] (out: 16-byte aligned, 4 floats; out[3] unspecified)
  void centroid(float* out) const
  {
#ifdef __SSE2__
    const __m128 h = _mm_set1_ps(0.5f);
    _mm_store_ps(
      out, _mm_add_ps(_mm_mul_ps(h, _mm_load_ps(Box.Lo)), _mm_mul_ps(h, _mm_load_ps(Box.Hi))));
#else
    for (int k = 0; k < 3; ++k)
    {
      out[k] = 0.5f * Box.Lo[k] + 0.5f * Box.Hi[k];
    }
    out[3] = 0.0f;
#endif
  }
  float centroid(int k) const
  {
    return 0.5f * Box.Lo[k] + 0.5f * Box.Hi[k];
  }
};
static_assert(sizeof(Ref) == 32, "Ref layout");

struct Range
{
  std::uint32_t Begin = 0, End = 0;
  FBox Box, Cent;
  int Depth = 0;
};

// Clamped on both sides: a centroid range of inf or a 0 * inf scale gives NaN, which converts to
// INT_MIN (SSE) or is undefined (scalar); found by the fuzz suite (regression case 3).
inline int binOf(float c, float lo, float scale)
{
  const float t = (c - lo) * scale;
  return t >= 0.0f ? std::min(kBins - 1, static_cast<int>(std::min(t, float(kBins)))) : 0;
}

/// Bins of the three axes for one ref (same arithmetic as binOf).
inline void binsOf(const Ref& ref, const FBox& cent, const float* scale4, int* out)
{
  alignas(16) float c[4];
  ref.centroid(c);
#ifdef __SSE2__
  const __m128 t =
    _mm_mul_ps(_mm_sub_ps(_mm_load_ps(c), _mm_load_ps(cent.Lo)), _mm_load_ps(scale4));
  alignas(16) std::int32_t idx[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(idx), _mm_cvttps_epi32(t));
  for (int k = 0; k < 3; ++k)
  {
    out[k] = std::max(0, std::min(kBins - 1, idx[k]));
  }
#else
  for (int k = 0; k < 3; ++k)
  {
    out[k] = binOf(c[k], cent.Lo[k], scale4[k]);
  }
#endif
}

/// Box of refs[b, e) and, grown into *cent, the box of their centroids.
inline FBox boxOf(const Ref* refs, std::uint32_t b, std::uint32_t e, FBox* cent)
{
  FBox box;
  for (std::uint32_t i = b; i < e; ++i)
  {
    box.grow(refs[i].Box);
    alignas(16) float c[4];
    refs[i].centroid(c);
    cent->grow(c);
  }
  return box;
}

/// Splits r (binned SAH, or object median when SAH cannot separate or the depth is large);
/// false when r is a leaf. Reorders refs[r.Begin, r.End).
bool splitRange(std::vector<Ref>& refs, const Range& r, int leafSize, Range& left, Range& right);

/// Sorts refs by the 63-bit Morton code of their centroids in `cent` (stable LSD radix sort,
/// ties keep the input order: deterministic). Returns the sorted codes.
std::vector<std::uint64_t> mortonSort(std::vector<Ref>& refs, const FBox& cent);

/// Splits a Morton-sorted range at its highest differing code bit (object median when all codes
/// are equal); false when r is a leaf.
bool splitMorton(const std::vector<Ref>& refs, const std::vector<std::uint64_t>& codes,
  const Range& r, int leafSize, Range& left, Range& right);
} // namespace bvh
} // namespace detail
} // namespace um
