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
  std::sort(halves.begin(), halves.end(),
    [](const Half& x, const Half& y) {
      return x.a != y.a ? x.a < y.a : x.b != y.b ? x.b < y.b : x.f < y.f;
    });
  const auto normal = [&](std::int32_t f)
  {
    const Tri& t = mesh.triangles[f];
    const Vec3& p = mesh.points[t[0]];
    return (mesh.points[t[1]] - p).cross(mesh.points[t[2]] - p).normalized();
  };
  const double cosMax = std::cos(options.angleDeg * M_PI / 180.0);
  std::vector<std::array<std::int32_t, 2>> edges;
  std::vector<double> cosines; // of the dihedral angle, per edge
  for (std::size_t i = 0; i + 1 < halves.size();)
  {
    std::size_t j = i + 1;
    while (j < halves.size() && halves[j].a == halves[i].a && halves[j].b == halves[i].b)
    {
      ++j;
    }
    const double c = j - i == 2 ? normal(halves[i].f).dot(normal(halves[i + 1].f)) : 1.0;
    if (j - i == 2 && c < cosMax)
    {
      edges.push_back({ halves[i].a, halves[i].b });
      cosines.push_back(c);
    }
    i = j;
  }
  // The edges of `subset` (indices into edges) in pieces of >= minEdges, in increasing order.
  const auto longPieces = [&](std::vector<std::size_t> subset)
  {
    std::sort(subset.begin(), subset.end());
    DisjointSets<std::int32_t> pieces(mesh.points.size());
    for (const std::size_t e : subset)
    {
      pieces.join(edges[e][0], edges[e][1]);
    }
    std::vector<std::int32_t> size(mesh.points.size(), 0);
    for (const std::size_t e : subset)
    {
      ++size[pieces.find(edges[e][0])];
    }
    subset.erase(
      std::remove_if(subset.begin(), subset.end(),
        [&](std::size_t e) { return size[pieces.find(edges[e][0])] < options.minEdges; }),
      subset.end());
    return subset;
  };
  std::vector<std::size_t> all(edges.size());
  for (std::size_t i = 0; i < all.size(); ++i)
  {
    all[i] = i;
  }
  std::vector<std::size_t> kept = longPieces(all);
  if (options.maxEdges > 0 && kept.size() > options.maxEdges)
  {
    // Sharpest first; the count in long pieces grows with k almost always (joining pieces can
    // lift a short one over minEdges), so a bisection on k finds the largest k that fits.
    std::stable_sort(all.begin(), all.end(),
      [&](std::size_t x, std::size_t y) { return cosines[x] < cosines[y]; });
    std::size_t lo = 0, hi = all.size();
    std::vector<std::size_t> best;
    while (lo < hi)
    {
      const std::size_t k = (lo + hi + 1) / 2;
      std::vector<std::size_t> sub =
        longPieces(std::vector<std::size_t>(all.begin(), all.begin() + k));
      if (sub.size() <= options.maxEdges)
      {
        lo = k;
        best.swap(sub);
      }
      else
      {
        hi = k - 1;
      }
    }
    kept.swap(best);
  }
  std::vector<std::array<std::int32_t, 2>> out;
  out.reserve(kept.size());
  for (const std::size_t e : kept)
  {
    out.push_back(edges[e]);
  }
  return out;
}
} // namespace um
