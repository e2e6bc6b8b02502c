// A locked border is kept edge for edge: two meshes decimated apart, each with the border
// they share locked, weld back into a manifold mesh (the tiled pipeline's seams). Meshes
// generated in code; the tests assert correctness, never time.
#include "umDecimate.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <utility>
#include <vector>

namespace
{
using um::DecimateOptions;
using um::TriangleMesh;
using um::Vec3;

// A (cols + 1) x (rows + 1) grid of spacing h (a power of two: exact x) on the side sign * y >= 0
// of the plane y = 0: a wall that crosses the plane at a grazing angle (it rises by h per row and
// leaves the plane by tilt * h), as a facade running along a seam does, with seeded noise (so the
// collapses have distinct costs). The row on y = 0 is the border (its vertices returned in
// `border`), a bumpy curve of x that is the same on both sides, bit for bit.
TriangleMesh halfGrid(int cols, int rows, double h, double sign, double tilt, unsigned seed,
  std::vector<std::int32_t>& border)
{
  TriangleMesh m;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.04, 0.04);
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= cols; ++i)
    {
      const double x = i * h;
      Vec3 p(x, sign * j * h * tilt, sign * j * h + 0.05 * std::sin(7 * x));
      if (j > 0)
        p += Vec3(noise(rng), tilt * noise(rng), noise(rng));
      else
        border.push_back(static_cast<std::int32_t>(m.points.size()));
      m.points.push_back(p);
    }
  auto id = [&](int i, int j) { return static_cast<std::int32_t>(j * (cols + 1) + i); };
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
    {
      // Both sides face +z.
      const std::int32_t a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      if (sign > 0)
      {
        m.triangles.push_back({ a, b, c });
        m.triangles.push_back({ a, c, d });
      }
      else
      {
        m.triangles.push_back({ a, c, b });
        m.triangles.push_back({ a, d, c });
      }
    }
  return m;
}

// Faces per undirected edge of a mesh whose vertices are named by their positions.
std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> edgeUsesByPosition(
  const std::vector<const TriangleMesh*>& parts)
{
  std::map<std::pair<std::array<double, 3>, std::array<double, 3>>, int> uses;
  for (const TriangleMesh* m : parts)
    for (const auto& t : m->triangles)
      for (int k = 0; k < 3; ++k)
      {
        const Vec3& p = m->points[t[k]];
        const Vec3& q = m->points[t[(k + 1) % 3]];
        std::array<double, 3> a{ p.x(), p.y(), p.z() }, b{ q.x(), q.y(), q.z() };
        if (b < a)
          std::swap(a, b);
        ++uses[{ a, b }];
      }
  return uses;
}

DecimateOptions lockedBorderOptions(const TriangleMesh& m, const std::vector<std::int32_t>& border)
{
  DecimateOptions opt;
  opt.fitIterations = 0;
  opt.targetFaces = static_cast<std::int64_t>(m.triangles.size() / 10);
  opt.lockedMask.assign(m.points.size(), 0);
  for (std::int32_t v : border)
    opt.lockedMask[v] = 1;
  return opt;
}
} // namespace

// The decimation never joins two locked border vertices by a new edge (a chord across the
// border): the border's own edges are the only edges between them, so the side across welds on
// without giving one of its edges a third face. The side across has every other border vertex
// (two Poisson solves cut the seam at different points, and the zip welds what matches): a
// chord of the fine side over one vertex is an edge of the coarse side. Before this rule the
// fine halves had 2 to 10 chords each and the welded pairs below up to 4 non-manifold edges.
TEST(DecimateLockedBorder, TwoHalvesDecimatedApartWeldManifold)
{
  for (double tilt : { 1.0, 0.05 })
    for (unsigned seed : { 1u, 2u, 3u })
    {
      std::vector<std::int32_t> borderA, borderB;
      const TriangleMesh a = halfGrid(40, 12, 0.125, +1, tilt, seed, borderA);
      const TriangleMesh b = halfGrid(20, 6, 0.25, -1, tilt, seed + 100, borderB);
      const um::DecimateResult ra = um::decimate(a, lockedBorderOptions(a, borderA));
      const um::DecimateResult rb = um::decimate(b, lockedBorderOptions(b, borderB));
      ASSERT_LT(ra.mesh.triangles.size(), a.triangles.size() / 2);
      ASSERT_LT(rb.mesh.triangles.size(), b.triangles.size() / 2);
      // Each half alone is manifold, and no edge between two of its border vertices has two
      // faces (only the border edges themselves, with one).
      for (const TriangleMesh* m : { &ra.mesh, &rb.mesh })
        for (const auto& kv : edgeUsesByPosition({ m }))
        {
          EXPECT_LE(kv.second, 2) << "tilt " << tilt << ", seed " << seed;
          if (kv.first.first[1] == 0 && kv.first.second[1] == 0)
            EXPECT_EQ(kv.second, 1)
              << "tilt " << tilt << ", seed " << seed << ": a chord across the locked border at x "
              << kv.first.first[0] << " - " << kv.first.second[0];
        }
      // Welded by position (the border vertices keep theirs exactly): every edge has at most two
      // faces (the coarse side's border edges over a fine vertex stay open: the zip fills those).
      int nonManifold = 0;
      for (const auto& kv : edgeUsesByPosition({ &ra.mesh, &rb.mesh }))
        nonManifold += kv.second > 2;
      EXPECT_EQ(nonManifold, 0) << "tilt " << tilt << ", seed " << seed;
    }
}
