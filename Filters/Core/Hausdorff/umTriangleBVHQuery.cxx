// TriangleBVH queries (umTriangleBVH.h): a depth-first traversal, nearer child first, the
// farther one stacked and skipped once it cannot beat the best squared distance so far; exact
// point-triangle distances in the leaves; the query variants (plain, bounded, hinted).
#include "umTriangleBVH.h"
#include "umTriangleBVHInternal.h"

#include "umPointTriangle.h"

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
namespace detail
{
namespace bvh
{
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
} // namespace bvh
} // namespace detail

void TriangleBVH::search(
  const Vec3& q, double& best2, std::int64_t& bestSlot, Vec3& bestPoint) const
{
  using namespace detail::bvh;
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
