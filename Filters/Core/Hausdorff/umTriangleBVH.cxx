#include "umTriangleBVH.h"

#include "umPointTriangle.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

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
constexpr int kMaxStack = 128;

float roundDown(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x)
  {
    f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  }
  return f;
}

float roundUp(double x)
{
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x)
  {
    f = std::nextafter(f, std::numeric_limits<float>::infinity());
  }
  return f;
}

struct Box
{
  double Lo[3] = { std::numeric_limits<double>::infinity(),
    std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity() };
  double Hi[3] = { -std::numeric_limits<double>::infinity(),
    -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity() };
  void grow(const Box& b)
  {
    for (int k = 0; k < 3; ++k)
    {
      Lo[k] = std::min(Lo[k], b.Lo[k]);
      Hi[k] = std::max(Hi[k], b.Hi[k]);
    }
  }
  void grow(const double* p)
  {
    for (int k = 0; k < 3; ++k)
    {
      Lo[k] = std::min(Lo[k], p[k]);
      Hi[k] = std::max(Hi[k], p[k]);
    }
  }
  double halfArea() const
  {
    const double dx = Hi[0] - Lo[0], dy = Hi[1] - Lo[1], dz = Hi[2] - Lo[2];
    if (!(dx >= 0.0))
    {
      return 0.0; // empty
    }
    return dx * dy + dy * dz + dz * dx;
  }
};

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
} // namespace

TriangleBVH::TriangleBVH(const TriangleMesh& mesh, int leafSize)
{
  build(mesh, std::min(32, std::max(1, leafSize)));
}

void TriangleBVH::build(const TriangleMesh& mesh, int leafSize)
{
  validateMesh(mesh, "TriangleBVH", true);

  Eigen::AlignedBox3d all;
  for (const Vec3& p : mesh.points)
  {
    all.extend(p);
  }
  Origin = all.center();

  const std::size_t n = mesh.triangles.size();
  std::vector<PackedTri> tris(n);
  std::vector<Box> boxes(n);
  std::vector<double> cent(3 * n);
  for (std::size_t t = 0; t < n; ++t)
  {
    const Tri& tri = mesh.triangles[t];
    PackedTri& pt = tris[t];
    for (int v = 0; v < 3; ++v)
    {
      const Vec3 q = mesh.points[static_cast<std::size_t>(tri[v])] - Origin;
      pt.V[3 * v + 0] = q.x();
      pt.V[3 * v + 1] = q.y();
      pt.V[3 * v + 2] = q.z();
      boxes[t].grow(pt.V + 3 * v);
    }
    for (int k = 0; k < 3; ++k)
    {
      cent[3 * t + k] = 0.5 * (boxes[t].Lo[k] + boxes[t].Hi[k]);
    }
  }

  std::vector<std::uint32_t> perm(n);
  std::iota(perm.begin(), perm.end(), 0u);
  Nodes.clear();
  Nodes.reserve(2 * ((n + leafSize - 1) / leafSize) + 1);
  Nodes.push_back(Node{});
  Depth = 0;

  // Iterative build with an explicit work list (depth-first, left before right), so the layout
  // depends only on the input.
  struct Task
  {
    std::uint32_t Node;
    std::uint32_t Begin, End;
    int Depth;
  };
  std::vector<Task> work;
  work.push_back(Task{ 0, 0, static_cast<std::uint32_t>(n), 0 });
  struct Bin
  {
    Box B;
    std::uint32_t Count = 0;
  };
  while (!work.empty())
  {
    const Task task = work.back();
    work.pop_back();
    Depth = std::max(Depth, task.Depth);
    Box nodeBox, centBox;
    for (std::uint32_t i = task.Begin; i < task.End; ++i)
    {
      nodeBox.grow(boxes[perm[i]]);
      centBox.grow(&cent[3 * perm[i]]);
    }
    Node& node = Nodes[task.Node];
    for (int k = 0; k < 3; ++k)
    {
      node.Lo[k] = roundDown(nodeBox.Lo[k]);
      node.Hi[k] = roundUp(nodeBox.Hi[k]);
    }
    const std::uint32_t count = task.End - task.Begin;
    if (count <= static_cast<std::uint32_t>(leafSize))
    {
      node.First = task.Begin;
      node.Count = count;
      continue;
    }

    std::uint32_t mid = task.Begin;
    bool split = false;
    if (task.Depth < kSahDepthLimit)
    {
      // Binned SAH over centroids.
      double bestCost = std::numeric_limits<double>::infinity();
      int bestAxis = -1, bestBin = -1;
      for (int axis = 0; axis < 3; ++axis)
      {
        const double lo = centBox.Lo[axis], ext = centBox.Hi[axis] - lo;
        if (!(ext > 0.0))
        {
          continue;
        }
        const double scale = kBins / ext;
        Bin bins[kBins];
        for (std::uint32_t i = task.Begin; i < task.End; ++i)
        {
          const std::uint32_t t = perm[i];
          const int b = std::min(kBins - 1, static_cast<int>((cent[3 * t + axis] - lo) * scale));
          bins[b].Count++;
          bins[b].B.grow(boxes[t]);
        }
        double rightArea[kBins];
        std::uint32_t rightCount[kBins];
        Box acc;
        std::uint32_t cnt = 0;
        for (int b = kBins - 1; b > 0; --b)
        {
          acc.grow(bins[b].B);
          cnt += bins[b].Count;
          rightArea[b] = acc.halfArea();
          rightCount[b] = cnt;
        }
        acc = Box{};
        cnt = 0;
        for (int b = 0; b < kBins - 1; ++b)
        {
          acc.grow(bins[b].B);
          cnt += bins[b].Count;
          if (cnt == 0 || rightCount[b + 1] == 0)
          {
            continue;
          }
          const double cost = acc.halfArea() * cnt + rightArea[b + 1] * rightCount[b + 1];
          if (cost < bestCost)
          {
            bestCost = cost;
            bestAxis = axis;
            bestBin = b + 1;
          }
        }
      }
      if (bestAxis >= 0)
      {
        const double lo = centBox.Lo[bestAxis];
        const double scale = kBins / (centBox.Hi[bestAxis] - lo);
        auto it = std::partition(perm.begin() + task.Begin, perm.begin() + task.End,
          [&](std::uint32_t t) {
            return std::min(kBins - 1, static_cast<int>((cent[3 * t + bestAxis] - lo) * scale)) <
              bestBin;
          });
        mid = static_cast<std::uint32_t>(it - perm.begin());
        split = mid > task.Begin && mid < task.End;
      }
    }
    if (!split)
    {
      // Object median along the longest centroid axis, ties by triangle index (deterministic).
      int axis = 0;
      for (int k = 1; k < 3; ++k)
      {
        if (centBox.Hi[k] - centBox.Lo[k] > centBox.Hi[axis] - centBox.Lo[axis])
        {
          axis = k;
        }
      }
      mid = task.Begin + count / 2;
      std::nth_element(perm.begin() + task.Begin, perm.begin() + mid, perm.begin() + task.End,
        [&](std::uint32_t a, std::uint32_t b) {
          const double ca = cent[3 * a + axis], cb = cent[3 * b + axis];
          return ca < cb || (ca == cb && a < b);
        });
    }
    const auto left = static_cast<std::uint32_t>(Nodes.size());
    Nodes[task.Node].First = left;
    Nodes[task.Node].Count = 0;
    Nodes.push_back(Node{});
    Nodes.push_back(Node{});
    // Right pushed first so the left subtree is laid out first.
    work.push_back(Task{ left + 1, mid, task.End, task.Depth + 1 });
    work.push_back(Task{ left, task.Begin, mid, task.Depth + 1 });
  }
  if (Depth >= kMaxStack - 1)
  {
    throw Error("TriangleBVH: hierarchy too deep"); // cannot happen: depth <= 40 + log2(n) + 1
  }
  Nodes.shrink_to_fit();

  Tris.resize(n);
  Ids.resize(n);
  SlotOf.resize(n);
  for (std::size_t s = 0; s < n; ++s)
  {
    Tris[s] = tris[perm[s]];
    Ids[s] = static_cast<std::int32_t>(perm[s]);
    SlotOf[perm[s]] = static_cast<std::uint32_t>(s);
  }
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
  const double* qd = q.data();
  if (boxDistance2(Nodes[0], qd) >= best2)
  {
    return;
  }
  std::uint32_t ni = 0;
  for (;;)
  {
    const Node& node = Nodes[ni];
    if (node.Count != 0)
    {
      const std::uint32_t end = node.First + node.Count;
      for (std::uint32_t s = node.First; s < end; ++s)
      {
        const double* v = Tris[s].V;
        Vec3 cp;
        const double d2 = closestPointOnTriangle(q, Eigen::Map<const Vec3>(v),
          Eigen::Map<const Vec3>(v + 3), Eigen::Map<const Vec3>(v + 6), cp);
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
  const double* v = Tris[s].V;
  Vec3 point;
  double best2 = closestPointOnTriangle(q, Eigen::Map<const Vec3>(v),
    Eigen::Map<const Vec3>(v + 3), Eigen::Map<const Vec3>(v + 6), point);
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
  const double* v = Tris[SlotOf[static_cast<std::size_t>(triangle)]].V;
  return std::sqrt(pointTriangleDistanceSquared(p - Origin, Eigen::Map<const Vec3>(v),
    Eigen::Map<const Vec3>(v + 3), Eigen::Map<const Vec3>(v + 6)));
}

Eigen::AlignedBox3d TriangleBVH::bounds() const
{
  Eigen::AlignedBox3d box;
  for (const PackedTri& t : Tris)
  {
    for (int v = 0; v < 3; ++v)
    {
      box.extend(Eigen::Map<const Vec3>(t.V + 3 * v) + Origin);
    }
  }
  return box;
}

std::size_t TriangleBVH::memoryBytes() const
{
  return Nodes.capacity() * sizeof(Node) + Tris.capacity() * sizeof(PackedTri) +
    Ids.capacity() * sizeof(std::int32_t) + SlotOf.capacity() * sizeof(std::uint32_t);
}
} // namespace um
