// How TriangleBVH splits a node (umTriangleBVH.h, BVHBuild): binned SAH over the three axes
// in one pass, or the highest differing bit of the centroids' Morton codes.
#include "umTriangleBVHInternal.h"
#include "umMorton.h"
#include "umRadixSort.h"

#include <numeric>

namespace um
{
namespace detail
{
namespace bvh
{
namespace
{
// The two children of r split at mid, one level deeper (their boxes are the caller's).
void setChildRanges(const Range& r, std::uint32_t mid, Range& left, Range& right)
{
  left.Begin = r.Begin;
  left.End = mid;
  right.Begin = mid;
  right.End = r.End;
  left.Depth = right.Depth = r.Depth + 1;
}
} // namespace

bool splitRange(std::vector<Ref>& refs, const Range& r, int leafSize, Range& left, Range& right)
{
  const std::uint32_t count = r.End - r.Begin;
  if (count <= static_cast<std::uint32_t>(leafSize))
  {
    return false;
  }
  Ref* data = refs.data();
  std::uint32_t mid = r.Begin;
  bool done = false;
  if (r.Depth < kSahDepthLimit)
  {
    struct Bin
    {
      FBox B;
      std::uint32_t N = 0;
    };
    Bin bins[3][kBins];
    alignas(16) float scale[4] = { 0, 0, 0, 0 };
    bool usable[3];
    for (int k = 0; k < 3; ++k)
    {
      const float ext = r.Cent.Hi[k] - r.Cent.Lo[k];
      usable[k] = ext > 0.0f && std::isfinite(kBins / ext);
      scale[k] = usable[k] ? kBins / ext : 0.0f;
    }
    for (std::uint32_t i = r.Begin; i < r.End; ++i)
    {
      const Ref& ref = data[i];
      int b[3];
      binsOf(ref, r.Cent, scale, b);
      for (int k = 0; k < 3; ++k)
      {
        Bin& bin = bins[k][b[k]];
        bin.N++;
        bin.B.grow(ref.Box);
      }
    }
    double bestCost = std::numeric_limits<double>::infinity();
    int bestAxis = -1, bestBin = -1;
    for (int k = 0; k < 3; ++k)
    {
      if (!usable[k])
      {
        continue;
      }
      double rightArea[kBins];
      std::uint32_t rightCount[kBins];
      FBox acc;
      std::uint32_t n = 0;
      for (int b = kBins - 1; b > 0; --b)
      {
        acc.grow(bins[k][b].B);
        n += bins[k][b].N;
        rightArea[b] = acc.halfArea();
        rightCount[b] = n;
      }
      acc = FBox{};
      n = 0;
      for (int b = 0; b < kBins - 1; ++b)
      {
        acc.grow(bins[k][b].B);
        n += bins[k][b].N;
        if (n == 0 || rightCount[b + 1] == 0)
        {
          continue;
        }
        const double cost = acc.halfArea() * n + rightArea[b + 1] * rightCount[b + 1];
        if (cost < bestCost)
        {
          bestCost = cost;
          bestAxis = k;
          bestBin = b + 1;
        }
      }
    }
    if (bestAxis >= 0)
    {
      // Partition (Hoare style, deterministic), growing the children's centroid boxes.
      auto goesLeft = [&](const Ref& ref)
      {
        int bb[3];
        binsOf(ref, r.Cent, scale, bb);
        return bb[bestAxis] < bestBin;
      };
      FBox leftCent, rightCent;
      Ref* i = data + r.Begin;
      Ref* j = data + r.End;
      for (;;)
      {
        while (i < j && goesLeft(*i))
        {
          {
            alignas(16) float c[4];
            i->centroid(c);
            leftCent.grow(c);
          }
          ++i;
        }
        while (i < j && !goesLeft(*(j - 1)))
        {
          --j;
          {
            alignas(16) float c[4];
            j->centroid(c);
            rightCent.grow(c);
          }
        }
        if (i >= j)
        {
          break;
        }
        std::swap(*i, *(j - 1)); // *i now goes left, *(j - 1) right
        {
          alignas(16) float c[4];
          i->centroid(c);
          leftCent.grow(c);
        }
        ++i;
        --j;
        {
          alignas(16) float c[4];
          j->centroid(c);
          rightCent.grow(c);
        }
      }
      mid = static_cast<std::uint32_t>(i - data);
      done = mid > r.Begin && mid < r.End;
      if (done)
      {
        left.Box = right.Box = FBox{};
        for (int b = 0; b < kBins; ++b)
        {
          (b < bestBin ? left : right).Box.grow(bins[bestAxis][b].B);
        }
        left.Cent = leftCent;
        right.Cent = rightCent;
      }
    }
  }
  if (!done)
  {
    // Object median along the longest centroid axis, ties by triangle index (deterministic).
    int axis = 0;
    for (int k = 1; k < 3; ++k)
    {
      if (r.Cent.Hi[k] - r.Cent.Lo[k] > r.Cent.Hi[axis] - r.Cent.Lo[axis])
      {
        axis = k;
      }
    }
    mid = r.Begin + count / 2;
    std::nth_element(data + r.Begin, data + mid, data + r.End,
      [axis](const Ref& a, const Ref& b)
      {
        const float ca = a.centroid(axis), cb = b.centroid(axis);
        return ca < cb || (ca == cb && a.id() < b.id());
      });
    left.Cent = right.Cent = FBox{};
    left.Box = boxOf(data, r.Begin, mid, &left.Cent);
    right.Box = boxOf(data, mid, r.End, &right.Cent);
  }
  setChildRanges(r, mid, left, right);
  return true;
}

/// Sorts refs by the 63-bit Morton code of their centroids in `cent` (stable LSD radix sort,
/// ties keep the input order: deterministic). Returns the sorted codes.
std::vector<std::uint64_t> mortonSort(std::vector<Ref>& refs, const FBox& cent)
{
  const std::size_t n = refs.size();
  std::vector<std::uint64_t> key(n);
  float scale[3];
  for (int k = 0; k < 3; ++k)
  {
    const float ext = cent.Hi[k] - cent.Lo[k];
    scale[k] = ext > 0.0f && std::isfinite(2097151.0f / ext) ? 2097151.0f / ext : 0.0f;
  }
  for (std::size_t i = 0; i < n; ++i)
  {
    std::uint64_t c[3];
    for (int k = 0; k < 3; ++k)
    {
      const float t = (refs[i].centroid(k) - cent.Lo[k]) * scale[k];
      c[k] = static_cast<std::uint64_t>(std::min(2097151.0f, std::max(0.0f, t)));
    }
    key[i] = (spreadBits3(c[0]) << 2) | (spreadBits3(c[1]) << 1) | spreadBits3(c[2]);
  }
  radixSortByKey(key, refs);
  return key;
}

/// Splits a Morton-sorted range at its highest differing code bit (object median when all codes
/// are equal); false when r is a leaf.
bool splitMorton(const std::vector<Ref>& refs, const std::vector<std::uint64_t>& codes,
  const Range& r, int leafSize, Range& left, Range& right)
{
  const std::uint32_t count = r.End - r.Begin;
  if (count <= static_cast<std::uint32_t>(leafSize))
  {
    return false;
  }
  std::uint32_t mid = r.Begin + count / 2;
  const std::uint64_t a = codes[r.Begin], b = codes[r.End - 1];
  if (a != b && r.Depth < kSahDepthLimit + 20)
  {
    int bit = 63;
    while (!(((a ^ b) >> bit) & 1u))
    {
      --bit;
    }
    // First index whose code has `bit` set (codes share the prefix above it: monotone).
    const std::uint64_t mask = std::uint64_t{ 1 } << bit;
    mid = static_cast<std::uint32_t>(
      std::partition_point(codes.begin() + r.Begin, codes.begin() + r.End,
        [mask](std::uint64_t c) { return (c & mask) == 0; }) -
      codes.begin());
  }
  left.Box = right.Box = FBox{};
  for (std::uint32_t i = r.Begin; i < mid; ++i)
  {
    left.Box.grow(refs[i].Box);
  }
  for (std::uint32_t i = mid; i < r.End; ++i)
  {
    right.Box.grow(refs[i].Box);
  }
  setChildRanges(r, mid, left, right);
  return true;
}
} // namespace bvh
} // namespace detail
} // namespace um
