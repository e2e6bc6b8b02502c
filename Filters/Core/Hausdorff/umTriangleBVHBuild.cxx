// TriangleBVH construction (umTriangleBVH.h): input checks, triangle references, the top
// levels built serially and the subtrees below them in parallel (same tree for any thread
// count), then the slot order and the recentred vertex copy the queries read.
#include "umTriangleBVH.h"
#include "umTriangleBVHInternal.h"

#include "umParallel.h"

#include <string>
#include <utility>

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

namespace detail
{
namespace bvh
{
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
} // namespace bvh
} // namespace detail

TriangleBVH::TriangleBVH(const TriangleMesh& mesh, int leafSize, int threads, BVHBuild method)
{
  build(mesh, std::min(32, std::max(1, leafSize)), threads, method);
}

void TriangleBVH::build(const TriangleMesh& mesh, int leafSize, int threads, BVHBuild method)
{
  using namespace detail::bvh;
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
    [&](std::size_t t)
    {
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
  auto split = [&](const Range& r, Range& left, Range& right)
  {
    return morton ? splitMorton(refs, codes, r, leafSize, left, right)
                  : splitRange(refs, r, leafSize, left, right);
  };
  Depth = buildSerial(split, root, leafSize, kParallelDepth, Nodes, &deferred, true);
  std::vector<std::vector<Node>> sub(deferred.size());
  std::vector<int> subDepth(deferred.size(), 0);
  parallelFor(
    deferred.size(),
    [&](std::size_t i)
    { subDepth[i] = buildSerial(split, deferred[i].R, leafSize, -1, sub[i], nullptr, false); },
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
    [&](std::size_t i)
    {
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
} // namespace um
