#include "umTriangleBVH.h"
#include "umMorton.h"
#include "umRadixSort.h"

#include "umParallel.h"
#include "umPointTriangle.h"

#include <algorithm>
#ifdef __SSE2__
#include <emmintrin.h>
#endif
#include <cmath>
#include <cstring>
#include <numeric>
#include <string>

#ifdef UM_BVH_COUNTERS
#include <atomic>
namespace um
{
namespace detail
{
std::atomic<std::uint64_t> gNodes{ 0 }, gTris{ 0 }, gQueries{ 0 };
}
}
#define UM_COUNT(x, n) detail::x.fetch_add(n, std::memory_order_relaxed)
#else
#define UM_COUNT(x, n) ((void)0)
#endif

namespace um
{
void validateMesh(const TriangleMesh& mesh, const char* what, bool requireTriangles)
{
  const std::string who(what);
  if (mesh.points.empty())
  {
    throw Error(who + ": the mesh has no points");
  }
  if (requireTriangles && mesh.triangles.empty())
  {
    throw Error(who + ": the mesh has no triangles");
  }
  if (mesh.points.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()) ||
    mesh.triangles.size() > static_cast<std::size_t>(std::numeric_limits<std::int32_t>::max()))
  {
    throw Error(who + ": more than 2^31-1 points or triangles");
  }
  for (std::size_t i = 0; i < mesh.points.size(); ++i)
  {
    if (!mesh.points[i].allFinite())
    {
      throw Error(who + ": point " + std::to_string(i) + " has a NaN or infinite coordinate");
    }
  }
  const auto np = static_cast<std::int64_t>(mesh.points.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    for (std::int32_t v : mesh.triangles[t])
    {
      if (v < 0 || v >= np)
      {
        throw Error(who + ": triangle " + std::to_string(t) + " refers to point " +
          std::to_string(v) + ", outside [0, " + std::to_string(np) + ")");
      }
    }
  }
}

namespace
{
constexpr int kBins = 16;
constexpr int kSahDepthLimit = 40; // beyond this depth: object-median splits (bounded depth)
constexpr int kParallelDepth = 4;  // subtrees rooted at this depth are built in parallel
constexpr int kMaxStack = 128;
constexpr float kInf = std::numeric_limits<float>::infinity();

float roundDown(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x)
  {
    f = std::nextafter(f, -kInf);
  }
  return f;
}

float roundUp(double x)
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

FBox boxOf(const Ref* refs, std::uint32_t b, std::uint32_t e, FBox* cent)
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
/// false when r is a leaf.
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
      auto goesLeft = [&](const Ref& ref) {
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
    std::nth_element(data + r.Begin, data + mid, data + r.End, [axis](const Ref& a, const Ref& b) {
      const float ca = a.centroid(axis), cb = b.centroid(axis);
      return ca < cb || (ca == cb && a.id() < b.id());
    });
    left.Cent = right.Cent = FBox{};
    left.Box = boxOf(data, r.Begin, mid, &left.Cent);
    right.Box = boxOf(data, mid, r.End, &right.Cent);
  }
  left.Begin = r.Begin;
  left.End = mid;
  right.Begin = mid;
  right.End = r.End;
  left.Depth = right.Depth = r.Depth + 1;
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
  left.Begin = r.Begin;
  left.End = mid;
  right.Begin = mid;
  right.End = r.End;
  left.Depth = right.Depth = r.Depth + 1;
  return true;
}

detail::BVHNode makeNode(const FBox& b)
{
  detail::BVHNode n{};
  for (int k = 0; k < 3; ++k)
  {
    n.Lo[k] = b.Lo[k];
    n.Hi[k] = b.Hi[k];
  }
  return n;
}

struct Deferred
{
  std::uint32_t Node;
  Range R;
};

/// Builds the subtree of `root` into `nodes` (root at index nodes.size() on entry... always 0
/// here: callers pass an empty vector). Ranges reaching `deferDepth` are left for later.
/// @return the maximum depth reached
template <class NodeVector, class Splitter>
int buildSerial(const Splitter& split, const Range& root, int leafSize, int deferDepth,
  NodeVector& nodes, std::vector<Deferred>* deferred, bool padAfterRoot)
{
  nodes.push_back(makeNode(root.Box));
  if (padAfterRoot)
  {
    nodes.push_back(detail::BVHNode{}); // never visited: puts sibling pairs at even indices
  }
  std::vector<std::pair<std::uint32_t, Range>> work;
  work.emplace_back(0u, root);
  int depth = root.Depth;
  while (!work.empty())
  {
    const auto [ni, r] = work.back();
    work.pop_back();
    depth = std::max(depth, r.Depth);
    if (deferred && r.Depth == deferDepth && r.End - r.Begin > static_cast<std::uint32_t>(leafSize))
    {
      deferred->push_back(Deferred{ ni, r });
      continue;
    }
    Range left, right;
    if (!split(r, left, right))
    {
      nodes[ni].First = r.Begin;
      nodes[ni].Count = r.End - r.Begin;
      continue;
    }
    const auto l = static_cast<std::uint32_t>(nodes.size());
    nodes[ni].First = l;
    nodes[ni].Count = 0;
    nodes.push_back(makeNode(left.Box));
    nodes.push_back(makeNode(right.Box));
    work.emplace_back(l + 1, right); // left subtree laid out first
    work.emplace_back(l, left);
  }
  return depth;
}
} // namespace

TriangleBVH::TriangleBVH(const TriangleMesh& mesh, int leafSize, int threads, BVHBuild method)
{
  build(mesh, std::min(32, std::max(1, leafSize)), threads, method);
}

void TriangleBVH::build(const TriangleMesh& mesh, int leafSize, int threads, BVHBuild method)
{
  validateMesh(mesh, "TriangleBVH", true);

  Eigen::AlignedBox3d all;
  for (const Vec3& p : mesh.points)
  {
    all.extend(p);
  }
  Origin = all.center();

  const std::size_t n = mesh.triangles.size();
  std::vector<Ref> refs(n);
  parallelFor(
    n,
    [&](std::size_t t) {
      const Tri& tri = mesh.triangles[t];
      Ref& ref = refs[t];
      for (int v = 0; v < 3; ++v)
      {
        const Vec3 q = mesh.points[static_cast<std::size_t>(tri[v])] - Origin;
        for (int k = 0; k < 3; ++k)
        {
          ref.Box.Lo[k] = std::min(ref.Box.Lo[k], roundDown(q[k]));
          ref.Box.Hi[k] = std::max(ref.Box.Hi[k], roundUp(q[k]));
        }
      }
      ref.setId(static_cast<std::uint32_t>(t));
    },
    threads, 16384);

  Range root;
  root.Begin = 0;
  root.End = static_cast<std::uint32_t>(n);
  root.Box = boxOf(refs.data(), 0, root.End, &root.Cent);

  Nodes.clear();
  Nodes.reserve(2 * ((n + leafSize - 1) / leafSize) + 1);
  std::vector<Deferred> deferred;
  const bool morton = method == BVHBuild::Morton;
  std::vector<std::uint64_t> codes;
  if (morton)
  {
    codes = mortonSort(refs, root.Cent);
  }
  auto split = [&](const Range& r, Range& left, Range& right) {
    return morton ? splitMorton(refs, codes, r, leafSize, left, right)
                  : splitRange(refs, r, leafSize, left, right);
  };
  Depth = buildSerial(split, root, leafSize, kParallelDepth, Nodes, &deferred, true);
  std::vector<std::vector<Node>> sub(deferred.size());
  std::vector<int> subDepth(deferred.size(), 0);
  parallelFor(
    deferred.size(),
    [&](std::size_t i) {
      subDepth[i] = buildSerial(split, deferred[i].R, leafSize, -1, sub[i], nullptr, false);
    },
    threads, 1);
  for (std::size_t i = 0; i < deferred.size(); ++i)
  {
    // Local index 0 is the deferred node itself; local j >= 1 goes to base + j - 1 (local
    // sibling pairs start at 1, so an even base keeps global pairs at even indices).
    if (Nodes.size() % 2 != 0)
    {
      Nodes.push_back(Node{});
    }
    const auto base = static_cast<std::uint32_t>(Nodes.size());
    for (std::size_t j = 0; j < sub[i].size(); ++j)
    {
      Node node = sub[i][j];
      if (node.Count == 0)
      {
        node.First = base + node.First - 1;
      }
      if (j == 0)
      {
        Nodes[deferred[i].Node] = node;
      }
      else
      {
        Nodes.push_back(node);
      }
    }
    std::vector<Node>().swap(sub[i]);
    Depth = std::max(Depth, subDepth[i]);
  }
  if (Depth >= kMaxStack - 1)
  {
    throw Error("TriangleBVH: hierarchy too deep"); // cannot happen: depth <= 40 + log2(n) + 1
  }
  Nodes.shrink_to_fit();

  Ids.resize(n);
  SlotOf.resize(n);
  Corners.resize(n);
  std::vector<std::uint32_t> remap(mesh.points.size(), std::numeric_limits<std::uint32_t>::max());
  std::uint32_t used = 0;
  for (std::size_t s = 0; s < n; ++s)
  {
    const std::uint32_t t = refs[s].id();
    Ids[s] = static_cast<std::int32_t>(t);
    SlotOf[t] = static_cast<std::uint32_t>(s);
    const Tri& tri = mesh.triangles[t];
    for (int v = 0; v < 3; ++v)
    {
      std::uint32_t& m = remap[static_cast<std::size_t>(tri[v])];
      if (m == std::numeric_limits<std::uint32_t>::max())
      {
        m = used++;
      }
      Corners[s][v] = m;
    }
  }
  std::vector<Ref>().swap(refs);
  Verts.resize(3 * static_cast<std::size_t>(used));
  parallelFor(
    mesh.points.size(),
    [&](std::size_t i) {
      const std::uint32_t m = remap[i];
      if (m != std::numeric_limits<std::uint32_t>::max())
      {
        const Vec3 q = mesh.points[i] - Origin; // the same arithmetic as the node boxes
        Verts[3 * m + 0] = q.x();
        Verts[3 * m + 1] = q.y();
        Verts[3 * m + 2] = q.z();
      }
    },
    threads, 16384);
}

template <class NodeT>
inline double boxDistance2(const NodeT& n, const double* q)
{
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k)
  {
    const double lo = static_cast<double>(n.Lo[k]) - q[k];
    const double hi = q[k] - static_cast<double>(n.Hi[k]);
    const double t = std::max(0.0, std::max(lo, hi));
    d2 += t * t;
  }
  return d2;
}

void TriangleBVH::search(
  const Vec3& q, double& best2, std::int64_t& bestSlot, Vec3& bestPoint) const
{
  struct Entry
  {
    std::uint32_t Node;
    double D2;
  };
  Entry stack[kMaxStack];
  int sp = 0;
#ifdef UM_BVH_COUNTERS
  std::uint64_t cNodes = 0, cTris = 0;
  struct Flush
  {
    std::uint64_t& N;
    std::uint64_t& T;
    ~Flush()
    {
      UM_COUNT(gNodes, N);
      UM_COUNT(gTris, T);
      UM_COUNT(gQueries, 1);
    }
  } flush{ cNodes, cTris };
#endif
  const double* qd = q.data();
  if (boxDistance2(Nodes[0], qd) >= best2)
  {
    return;
  }
  std::uint32_t ni = 0;
  for (;;)
  {
    const Node& node = Nodes[ni];
#ifdef UM_BVH_COUNTERS
    ++cNodes;
    cTris += node.Count;
#endif
    if (node.Count != 0)
    {
      const std::uint32_t end = node.First + node.Count;
      for (std::uint32_t s = node.First; s < end; ++s)
      {
        Vec3 cp;
        const double d2 = slotDistance2(q, s, cp);
        if (d2 < best2)
        {
          best2 = d2;
          bestSlot = s;
          bestPoint = cp;
        }
      }
    }
    else
    {
      std::uint32_t near = node.First, far = node.First + 1;
      double dn = boxDistance2(Nodes[near], qd);
      double df = boxDistance2(Nodes[far], qd);
      if (df < dn)
      {
        std::swap(near, far);
        std::swap(dn, df);
      }
      if (dn < best2)
      {
        if (df < best2)
        {
          stack[sp++] = Entry{ far, df };
        }
        ni = near;
        continue;
      }
    }
    // Pop the next subtree that can still hold something closer.
    for (;;)
    {
      if (sp == 0)
      {
        return;
      }
      const Entry& e = stack[--sp];
      if (e.D2 < best2)
      {
        ni = e.Node;
        break;
      }
    }
  }
}

double TriangleBVH::slotDistance2(const Vec3& q, std::size_t slot, Vec3& cp) const
{
  const auto& c = Corners[slot];
  return closestPointOnTriangle(q, Eigen::Map<const Vec3>(&Verts[3 * std::size_t{ c[0] }]),
    Eigen::Map<const Vec3>(&Verts[3 * std::size_t{ c[1] }]),
    Eigen::Map<const Vec3>(&Verts[3 * std::size_t{ c[2] }]), cp);
}

TriangleBVH::Hit TriangleBVH::makeHit(double best2, std::int64_t slot, const Vec3& point) const
{
  Hit hit;
  if (slot >= 0)
  {
    hit.distance = std::sqrt(best2);
    hit.triangle = Ids[static_cast<std::size_t>(slot)];
    hit.point = point + Origin;
  }
  return hit;
}

TriangleBVH::Hit TriangleBVH::closest(const Vec3& p) const
{
  return closestWithin(p, std::numeric_limits<double>::infinity());
}

TriangleBVH::Hit TriangleBVH::closestWithin(const Vec3& p, double upperBound) const
{
  const Vec3 q = p - Origin;
  double best2 = upperBound * upperBound;
  if (!(upperBound > 0.0))
  {
    return Hit{};
  }
  std::int64_t slot = -1;
  Vec3 point = Vec3::Zero();
  search(q, best2, slot, point);
  return makeHit(best2, slot, point);
}

TriangleBVH::Hit TriangleBVH::closestWithHint(const Vec3& p, std::int32_t hint) const
{
  if (hint < 0 || static_cast<std::size_t>(hint) >= SlotOf.size())
  {
    return closest(p);
  }
  const Vec3 q = p - Origin;
  const std::uint32_t s = SlotOf[static_cast<std::size_t>(hint)];
  Vec3 point;
  double best2 = slotDistance2(q, s, point);
  std::int64_t slot = s;
  search(q, best2, slot, point);
  return makeHit(best2, slot, point);
}

double TriangleBVH::distanceToTriangle(const Vec3& p, std::int32_t triangle) const
{
  if (triangle < 0 || static_cast<std::size_t>(triangle) >= SlotOf.size())
  {
    throw Error("TriangleBVH::distanceToTriangle: triangle index out of range");
  }
  Vec3 cp;
  return std::sqrt(slotDistance2(p - Origin, SlotOf[static_cast<std::size_t>(triangle)], cp));
}

Eigen::AlignedBox3d TriangleBVH::bounds() const
{
  Eigen::AlignedBox3d box;
  for (std::size_t i = 0; i < Verts.size(); i += 3)
  {
    box.extend(Eigen::Map<const Vec3>(&Verts[i]) + Origin);
  }
  return box;
}

std::size_t TriangleBVH::memoryBytes() const
{
  return Nodes.capacity() * sizeof(Node) + Verts.capacity() * sizeof(double) +
    Corners.capacity() * sizeof(Corners[0]) + Ids.capacity() * sizeof(std::int32_t) +
    SlotOf.capacity() * sizeof(std::uint32_t);
}
} // namespace um
