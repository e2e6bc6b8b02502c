// Bounding-volume hierarchy over the triangles of a mesh, for exact closest-point queries.
// Plain C++17 + Eigen, no VTK.
#pragma once

#include "umTypes.h"

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <new>
#include <vector>

namespace um
{
namespace detail
{
/// One BVH node: 32 bytes, float box rounded outward (a valid lower bound for box distances).
struct BVHNode
{
  float Lo[3];
  float Hi[3];
  std::uint32_t First; ///< internal: index of the left child (right = First + 1); leaf: first slot
  std::uint32_t Count; ///< 0 for internal nodes, else number of triangles of the leaf
};

/// Allocator aligning to 64 bytes, so sibling nodes (32 bytes each, pairs at even indices)
/// share one cache line.
template <class T>
struct CacheAlignedAllocator
{
  using value_type = T;
  CacheAlignedAllocator() = default;
  template <class U>
  CacheAlignedAllocator(const CacheAlignedAllocator<U>&) noexcept
  {
  }
  T* allocate(std::size_t n)
  {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(64)));
  }
  void deallocate(T* p, std::size_t) noexcept { ::operator delete(p, std::align_val_t(64)); }
  template <class U>
  bool operator==(const CacheAlignedAllocator<U>&) const noexcept
  {
    return true;
  }
  template <class U>
  bool operator!=(const CacheAlignedAllocator<U>&) const noexcept
  {
    return false;
  }
};
} // namespace detail

/// Checks a mesh for the core's input rules and throws um::Error with a message naming `what`
/// (e.g. "oneSidedDistance: `to`") on: no points, no triangles (when `requireTriangles`),
/// NaN/Inf coordinates, triangle indices outside [0, points.size()).
///
/// @param[in] mesh  mesh to check
/// @param[in] what  prefix for the error message
/// @param[in] requireTriangles  whether an empty triangle list is an error
void validateMesh(const TriangleMesh& mesh, const char* what, bool requireTriangles);

/// How TriangleBVH splits its nodes.
enum class BVHBuild
{
  /// Binned surface-area heuristic (16 bins, three axes): best query speed, slower build
  /// (about 0.8 us per triangle on one core here).
  SAH,
  /// Split at the highest differing bit of the centroids' 63-bit Morton codes (radix-sorted):
  /// about 2x faster build, queries about 20% slower. Worth it when the hierarchy serves fewer
  /// queries than it has triangles.
  Morton,
};

/// Axis-aligned BVH over the triangles of a TriangleMesh, answering "closest point of the
/// surface to p" exactly (double precision point-triangle distances, see umPointTriangle.h).
///
/// Build: binned SAH (16 bins, all three axes in one pass) on triangle centroids, or Morton-code
/// splits (BVHBuild), leaves of at most `leafSize` triangles, nodes in one compact array (32 bytes
/// each: float boxes rounded outward, so box distances remain valid lower bounds). The top 4 levels
/// are built serially, the subtrees below them in parallel; the result does not depend on the
/// thread count.
///
/// Precision: all coordinates are recentred on the centre of the mesh's bounding box (in
/// double) before anything else, so a mesh translated by 1e6 (UTM-size coordinates) gives the
/// same distances up to the rounding of the translated input itself (about 1e-16 * 1e6 = 1e-10
/// absolute; the tests assert 1e-9 of the bounding-box diagonal). Query points are given and
/// hits returned in the original coordinates.
///
/// Queries are const and thread-safe. Unreferenced points of the mesh are ignored (only the
/// surface counts); degenerate triangles are kept and behave as segments or points.
///
/// \bug Memory is about 60 bytes per triangle plus 24 per used point (nodes, corner indices,
/// index maps, a recentred double copy of the points); ties between equidistant triangles are
/// broken by traversal order, so `Hit::triangle` (not the distance) may depend on the query variant
/// / hint used. Squared distances overflow for coordinates beyond about 1e150 (after
/// recentring): such queries return distance +inf and triangle -1, never NaN. No progress or
/// abort inside the build (about 1 s for 1.5M triangles on one core).
class TriangleBVH
{
public:
  /// Builds the hierarchy.
  ///
  /// @param[in] mesh      the surface; copied (recentred), need not outlive the BVH
  /// @param[in] leafSize  maximum triangles per leaf (clamped to [1, 32])
  /// @param[in] threads   worker threads for the build (0: default); the hierarchy is the same
  ///                      for any thread count (fixed split into subtrees at depth 4)
  /// @param[in] method    node splitting (see BVHBuild); distances do not depend on it
  /// @throws um::Error    no points, no triangles, NaN/Inf coordinates, out-of-range indices
  explicit TriangleBVH(
    const TriangleMesh& mesh, int leafSize = 4, int threads = 0, BVHBuild method = BVHBuild::SAH);

  /// One closest-point answer. `triangle` is -1 when nothing was found (only from the bounded
  /// variants); then distance is +inf.
  struct Hit
  {
    double distance = std::numeric_limits<double>::infinity();
    std::int32_t triangle = -1; ///< index into the mesh's `triangles`
    Vec3 point = Vec3::Zero();  ///< closest surface point, original coordinates
  };

  /// Closest point of the surface to p (exact).
  Hit closest(const Vec3& p) const;

  /// Closest point if its distance is strictly below `upperBound`, else a Hit with
  /// triangle == -1 (early exit: whole subtrees farther than the bound are skipped).
  Hit closestWithin(const Vec3& p, double upperBound) const;

  /// Same answer (distance) as closest(p), but starts from the distance to triangle `hint`
  /// (e.g. the previous query's triangle for spatially coherent query points), which
  /// prunes most of the tree at once. hint < 0 or out of range: same as closest(p).
  Hit closestWithHint(const Vec3& p, std::int32_t hint) const;

  /// Exact distance from p to one triangle of the mesh (index into the mesh's `triangles`).
  double distanceToTriangle(const Vec3& p, std::int32_t triangle) const;

  /// The recentring offset (centre of the bounding box of the mesh points).
  const Vec3& origin() const { return Origin; }
  /// Bounding box of the points the triangles use, original coordinates.
  Eigen::AlignedBox3d bounds() const;
  std::size_t triangleCount() const { return Ids.size(); }
  std::size_t nodeCount() const { return Nodes.size(); }
  /// Maximum root-to-leaf depth (root = 0).
  int depth() const { return Depth; }
  /// Bytes held by the hierarchy (nodes, corner indices, recentred points, index maps).
  std::size_t memoryBytes() const;

private:
  using Node = detail::BVHNode;
  void build(const TriangleMesh& mesh, int leafSize, int threads, BVHBuild method);
  /// Core traversal in recentred coordinates: improves (best2, bestSlot, bestPoint) in place.
  void search(const Vec3& q, double& best2, std::int64_t& bestSlot, Vec3& bestPoint) const;
  Hit makeHit(double best2, std::int64_t slot, const Vec3& point) const;
  /// Squared distance from recentred q to the triangle in `slot`, closest point in `cp`.
  double slotDistance2(const Vec3& q, std::size_t slot, Vec3& cp) const;

  std::vector<Node, detail::CacheAlignedAllocator<Node>> Nodes; ///< sibling pairs at even indices
  /// Recentred coordinates (x y z ...) of the points the triangles use, in first-use order of
  /// the slots, so the corners of a leaf's triangles are close in memory.
  std::vector<double> Verts;
  std::vector<std::array<std::uint32_t, 3>> Corners; ///< per slot: corner indices into Verts/3
  std::vector<std::int32_t> Ids;                     ///< slot -> mesh triangle index
  std::vector<std::uint32_t> SlotOf;                 ///< mesh triangle index -> slot
  Vec3 Origin = Vec3::Zero();
  int Depth = 0;
};
} // namespace um
