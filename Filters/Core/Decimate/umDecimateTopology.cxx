#include "umDecimateTopology.h"

#include "umDisjointSets.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace um
{
namespace
{

// Fewest faces of a component of Euler characteristic chi with b boundary loops of 3 edges (see
// surfaceTopology()): capping every loop with a fan of 3 faces gives a closed surface.
std::size_t minimumFaces(std::int64_t chi, std::int64_t b)
{
  const double chiClosed = static_cast<double>(chi + b);
  const double vMin = std::ceil((7.0 + std::sqrt(std::max(0.0, 49.0 - 24.0 * chiClosed))) / 2.0);
  const std::int64_t closed =
    std::max<std::int64_t>(4, 2 * (static_cast<std::int64_t>(vMin) - chi - b));
  return static_cast<std::size_t>(
    std::max<std::int64_t>(std::max<std::int64_t>(b, 1), closed - 3 * b));
}
bool validIndices(const TriangleMesh& mesh, const Tri& f)
{
  const auto n = static_cast<std::int64_t>(mesh.points.size());
  return f[0] >= 0 && f[1] >= 0 && f[2] >= 0 && f[0] < n && f[1] < n && f[2] < n;
}
} // namespace

SurfaceTopology surfaceTopology(const TriangleMesh& mesh)
{
  SurfaceTopology t;
  const std::size_t nv = mesh.points.size();
  std::vector<Tri> tris;
  tris.reserve(mesh.triangles.size());
  for (const Tri& f : mesh.triangles)
  {
    if (f[0] != f[1] && f[1] != f[2] && f[2] != f[0] && validIndices(mesh, f))
    {
      tris.push_back(f);
    }
  }
  if (tris.empty())
  {
    return t;
  }
  DisjointSets<std::int32_t> comp(nv);
  std::vector<std::pair<std::int32_t, std::int32_t>> edges;
  edges.reserve(3 * tris.size());
  for (const Tri& f : tris)
  {
    comp.join(f[0], f[1]);
    comp.join(f[0], f[2]);
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t a = f[k], b = f[(k + 1) % 3];
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  // Per component root: V, E, F, boundary loops.
  std::vector<std::int64_t> cv(nv, 0), ce(nv, 0), cf(nv, 0), cb(nv, 0);
  std::vector<char> used(nv, 0);
  for (const Tri& f : tris)
  {
    ++cf[comp.find(f[0])];
    for (const std::int32_t v : f)
    {
      used[v] = 1;
    }
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (used[v])
    {
      ++cv[comp.find(static_cast<std::int32_t>(v))];
    }
  }
  DisjointSets<std::int32_t> loops(nv);
  std::vector<char> onBoundary(nv, 0);
  for (std::size_t i = 0; i < edges.size();)
  {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j] == edges[i])
    {
      ++j;
    }
    ++ce[comp.find(edges[i].first)];
    if (j - i == 1)
    {
      loops.join(edges[i].first, edges[i].second);
      onBoundary[edges[i].first] = onBoundary[edges[i].second] = 1;
    }
    i = j;
  }
  for (std::size_t v = 0; v < nv; ++v)
  {
    const auto vi = static_cast<std::int32_t>(v);
    if (onBoundary[v] && loops.find(vi) == vi)
    {
      ++cb[comp.find(vi)];
    }
  }
  t.smallestComponentFaces = tris.size();
  for (std::size_t v = 0; v < nv; ++v)
  {
    if (!used[v] || comp.find(static_cast<std::int32_t>(v)) != static_cast<std::int32_t>(v))
    {
      continue;
    }
    ++t.components;
    t.closedComponents += cb[v] == 0;
    t.boundaryLoops += static_cast<std::size_t>(cb[v]);
    const std::int64_t chi = cv[v] - ce[v] + cf[v];
    const std::int64_t twiceGenus = 2 - chi - cb[v];
    t.genus += twiceGenus >= 0 ? twiceGenus / 2 : -((1 - twiceGenus) / 2);
    t.smallestComponentFaces = std::min(t.smallestComponentFaces, static_cast<std::size_t>(cf[v]));
    t.minimumFaces += minimumFaces(chi, cb[v]);
  }
  return t;
}

std::size_t dropSmallComponents(TriangleMesh& mesh, std::size_t minFaces)
{
  if (minFaces <= 1 || mesh.triangles.empty())
  {
    return 0;
  }
  for (const Tri& f : mesh.triangles)
  {
    if (!validIndices(mesh, f))
    {
      return 0; // left to decimate() to report
    }
  }
  DisjointSets<std::int32_t> comp(mesh.points.size());
  for (const Tri& f : mesh.triangles)
  {
    comp.join(f[0], f[1]);
    comp.join(f[0], f[2]);
  }
  std::vector<std::size_t> faces(mesh.points.size(), 0);
  for (const Tri& f : mesh.triangles)
  {
    ++faces[comp.find(f[0])];
  }
  std::size_t dropped = 0;
  for (std::size_t v = 0; v < faces.size(); ++v)
  {
    dropped += faces[v] > 0 && faces[v] < minFaces;
  }
  if (dropped == 0)
  {
    return 0;
  }
  std::size_t n = 0;
  for (const Tri& f : mesh.triangles)
  {
    if (faces[comp.find(f[0])] >= minFaces)
    {
      mesh.triangles[n++] = f;
    }
  }
  mesh.triangles.resize(n);
  return dropped;
}
} // namespace um
