// See umDecimateFeatureEdges.h.
#include "umDecimateFeatureEdges.h"

#include "umDisjointSets.h"

#include <algorithm>
#include <cmath>

namespace um
{
std::vector<std::array<std::int32_t, 2>> dihedralFeatureEdges(const TriangleMesh& mesh,
  const std::vector<std::uint8_t>& mask, const FeatureEdgeOptions& options)
{
  const bool needMask = options.mask != FeatureEdgeMask::None;
  if (needMask && mask.size() != mesh.points.size())
  {
    throw Error("dihedralFeatureEdges: the mask needs one entry per point");
  }
  const auto marked = [&](std::int32_t a, std::int32_t b)
  {
    switch (options.mask)
    {
      case FeatureEdgeMask::Both:
        return mask[a] && mask[b];
      case FeatureEdgeMask::One:
        return mask[a] || mask[b];
      default:
        return true;
    }
  };
  struct Half
  {
    std::int32_t a, b, f;
  };
  std::vector<Half> halves;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
  {
    const Tri& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k)
    {
      const std::int32_t a = t[k], b = t[(k + 1) % 3];
      if (a != b && marked(a, b))
      {
        halves.push_back({ std::min(a, b), std::max(a, b), static_cast<std::int32_t>(f) });
      }
    }
  }
  std::sort(halves.begin(), halves.end(), [](const Half& x, const Half& y)
    { return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.f < y.f; });
  const auto normal = [&](std::int32_t f)
  {
    const Tri& t = mesh.triangles[f];
    const Vec3& p = mesh.points[t[0]];
    return (mesh.points[t[1]] - p).cross(mesh.points[t[2]] - p).normalized();
  };
  const double cosMax = std::cos(options.angleDeg * M_PI / 180.0);
  std::vector<std::array<std::int32_t, 2>> edges;
  for (std::size_t i = 0; i + 1 < halves.size();)
  {
    std::size_t j = i + 1;
    while (j < halves.size() && halves[j].a == halves[i].a && halves[j].b == halves[i].b)
    {
      ++j;
    }
    if (j - i == 2 && normal(halves[i].f).dot(normal(halves[i + 1].f)) < cosMax)
    {
      edges.push_back({ halves[i].a, halves[i].b });
    }
    i = j;
  }
  DisjointSets<std::int32_t> pieces(mesh.points.size());
  for (const auto& e : edges)
  {
    pieces.join(e[0], e[1]);
  }
  std::vector<std::int32_t> size(mesh.points.size(), 0);
  for (const auto& e : edges)
  {
    ++size[pieces.find(e[0])];
  }
  edges.erase(std::remove_if(edges.begin(), edges.end(),
                [&](const std::array<std::int32_t, 2>& e)
                { return size[pieces.find(e[0])] < options.minEdges; }),
    edges.end());
  return edges;
}
} // namespace um
