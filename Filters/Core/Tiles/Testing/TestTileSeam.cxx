// Seams: two (or four) tiles of one surface, tessellated differently, cropped
// at the tile cores and zipped, come back closed, manifold and without
// duplicate vertices; locked seam vertices survive decimation.
#include "umTileCrop.h"
#include "umTileSeam.h"

#include "umDecimate.h"
#include "umGridMesh.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <set>
#include <utility>

using namespace um;
using namespace um::tiles;

namespace
{
/// UV sphere of radius 1 at the origin, rotated about z by `turn` radians.
TriangleMesh uvSphere(int slices, int stacks, double turn)
{
  TriangleMesh m;
  m.points.emplace_back(0, 0, 1);
  for (int j = 1; j < stacks; ++j)
    for (int i = 0; i < slices; ++i)
    {
      const double th = M_PI * j / stacks, ph = 2 * M_PI * i / slices + turn;
      m.points.emplace_back(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
    }
  m.points.emplace_back(0, 0, -1);
  const int south = static_cast<int>(m.points.size()) - 1;
  auto id = [&](int j, int i) { return 1 + (j - 1) * slices + (i % slices); };
  for (int i = 0; i < slices; ++i)
    m.triangles.push_back({ 0, id(1, i), id(1, i + 1) });
  for (int j = 1; j + 1 < stacks; ++j)
    for (int i = 0; i < slices; ++i)
    {
      m.triangles.push_back({ id(j, i), id(j + 1, i), id(j + 1, i + 1) });
      m.triangles.push_back({ id(j, i), id(j + 1, i + 1), id(j, i + 1) });
    }
  for (int i = 0; i < slices; ++i)
    m.triangles.push_back({ south, id(stacks - 1, i + 1), id(stacks - 1, i) });
  return m;
}

/// A terrain z = 0.3 sin(x) cos(0.7 y) over the square, as an n x n grid.
TriangleMesh terrain(double x0, double x1, double y0, double y1, int n)
{
  return um::makeGrid(n, n,
    [&](int i, int j)
    {
      const double x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * j / n;
      return um::Vec3(x, y, 0.3 * std::sin(x) * std::cos(0.7 * y));
    });
}

void append(TriangleMesh& all, std::vector<int>& tileOf, const TriangleMesh& part, int tile)
{
  const auto base = static_cast<std::int32_t>(all.points.size());
  all.points.insert(all.points.end(), part.points.begin(), part.points.end());
  tileOf.insert(tileOf.end(), part.points.size(), tile);
  for (Tri t : part.triangles)
  {
    for (auto& v : t)
      v += base;
    all.triangles.push_back(t);
  }
}

struct EdgeStats
{
  std::size_t boundary = 0, nonManifold = 0, badOrientation = 0;
};

EdgeStats edgeStats(const TriangleMesh& m)
{
  std::map<std::pair<int, int>, int> directed;
  for (const Tri& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      ++directed[{ t[k], t[(k + 1) % 3] }];
  EdgeStats s;
  std::set<std::pair<int, int>> seen;
  for (const auto& d : directed)
  {
    const auto key = std::make_pair(
      std::min(d.first.first, d.first.second), std::max(d.first.first, d.first.second));
    if (!seen.insert(key).second)
      continue;
    const int fwd = d.second;
    const auto it = directed.find({ d.first.second, d.first.first });
    const int back = it == directed.end() ? 0 : it->second;
    if (fwd + back == 1)
      ++s.boundary;
    else if (fwd + back > 2)
      ++s.nonManifold;
    else if (fwd != 1 || back != 1)
      ++s.badOrientation;
  }
  return s;
}

std::size_t duplicatePositions(const TriangleMesh& m)
{
  std::set<std::array<double, 3>> seen;
  std::size_t dup = 0;
  for (const Vec3& p : m.points)
    dup += !seen.insert({ p.x(), p.y(), p.z() }).second;
  return dup;
}
/// 2 x 2 tiles of 5 at the origin.
Tiling twoByTwoTiles()
{
  Tiling t;
  t.originX = 0;
  t.originY = 0;
  t.size = 5;
  t.nx = 2;
  t.ny = 2;
  return t;
}

/// How one tile's solve of the terrain comes out: grid resolution, grid start moved out by
/// (dx, dy), surface lifted by dz.
struct TileSurface
{
  int res;
  double dx = 0, dy = 0, dz = 0;
};

/// The four tiles' cropped pieces of one terrain, each its own surface over its core plus a
/// margin, as four separate solves would give.
void fourTerrainTiles(
  const Tiling& t, const TileSurface (&s)[4], TriangleMesh& all, std::vector<int>& tileOf)
{
  for (int k = 0; k < 4; ++k)
  {
    const int i = k % 2, j = k / 2;
    const double x0 = t.planeX(i), y0 = t.planeY(j);
    TriangleMesh m = terrain(x0 - 1.1 - s[k].dx, x0 + 6.3, y0 - 0.9 - s[k].dy, y0 + 6.2, s[k].res);
    for (Vec3& p : m.points)
      p.z() += s[k].dz;
    append(all, tileOf, cropToRectangle(m, x0, x0 + 5, y0, y0 + 5).mesh, k);
  }
}
} // namespace

TEST(TileSeam, TwoHalfSpheresFromDifferentTessellationsZipClosed)
{
  Tiling t;
  t.originX = -4;
  t.originY = -2;
  t.size = 4;
  t.nx = 2;
  t.ny = 1;
  const CropResult a = cropToRectangle(uvSphere(40, 20, 0.013), -4, 0, -2, 2);
  const CropResult b = cropToRectangle(uvSphere(37, 23, 0.071), 0, 4, -2, 2);
  TriangleMesh all;
  std::vector<int> tileOf;
  append(all, tileOf, a.mesh, 0);
  append(all, tileOf, b.mesh, 1);
  const std::size_t before = countSeamBoundaryEdges(all, t);
  EXPECT_GT(before, 60u); // both cut circles are open
  EXPECT_EQ(edgeStats(all).boundary, before);
  ZipOptions o;
  o.weldTolerance = 0.05;
  const ZipReport r = zipSeams(all, tileOf, t, o);
  EXPECT_GT(r.welded, 0u);
  EXPECT_EQ(r.seamBoundaryEdges, 0u);
  EXPECT_EQ(r.openChains, 0u);
  const EdgeStats s = edgeStats(all);
  EXPECT_EQ(s.boundary, 0u);
  EXPECT_EQ(s.nonManifold, 0u);
  EXPECT_EQ(s.badOrientation, 0u);
  EXPECT_EQ(duplicatePositions(all), 0u);
  // A closed sphere: V - E + F = 2.
  const long long V = static_cast<long long>(all.points.size());
  const long long F = static_cast<long long>(all.triangles.size());
  EXPECT_EQ(V - 3 * F / 2 + F, 2);
}

TEST(TileSeam, FourTerrainTilesMeetAtTheCornerWithoutCracks)
{
  const Tiling t = twoByTwoTiles();
  TriangleMesh all;
  std::vector<int> tileOf;
  fourTerrainTiles(t, { { 23 }, { 29 }, { 31 }, { 19 } }, all, tileOf);
  EXPECT_GT(countSeamBoundaryEdges(all, t), 100u);
  ZipOptions o;
  o.weldTolerance = 0.1;
  const ZipReport r = zipSeams(all, tileOf, t, o);
  EXPECT_EQ(r.seamBoundaryEdges, 0u);
  const EdgeStats s = edgeStats(all);
  EXPECT_EQ(s.nonManifold, 0u);
  EXPECT_EQ(s.badOrientation, 0u);
  EXPECT_EQ(duplicatePositions(all), 0u);
  // What stays open is the scene's outer border only: every boundary vertex on
  // it.
  std::map<std::pair<int, int>, int> uses;
  for (const Tri& f : all.triangles)
    for (int k = 0; k < 3; ++k)
      ++uses[{ std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3]) }];
  for (const auto& u : uses)
    if (u.second == 1)
      for (int v : { u.first.first, u.first.second })
      {
        const Vec3& p = all.points[v];
        EXPECT_TRUE(p.x() == 0 || p.x() == 10 || p.y() == 0 || p.y() == 10) << p.transpose();
      }
}

TEST(TileSeam, LockedSeamVerticesSurviveDecimation)
{
  const CropResult a = cropToRectangle(uvSphere(60, 30, 0.02), -4, 0, -2, 2);
  DecimateOptions o;
  o.targetReduction = 0.8;
  o.lockedMask.resize(a.mesh.points.size());
  std::size_t locked = 0;
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
  {
    o.lockedMask[i] = (a.onPlane[i] & OnMaxX) ? 1 : 0;
    locked += o.lockedMask[i];
  }
  ASSERT_GT(locked, 50u);
  const DecimateResult d = decimate(a.mesh, o);
  EXPECT_LT(d.mesh.triangles.size(), a.mesh.triangles.size() / 4);
  std::set<std::array<double, 3>> out;
  for (const Vec3& p : d.mesh.points)
    out.insert({ p.x(), p.y(), p.z() });
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
    if (o.lockedMask[i])
    {
      const Vec3& p = a.mesh.points[i];
      EXPECT_TRUE(out.count({ p.x(), p.y(), p.z() })) << "locked vertex " << i << " lost";
    }
  // Still exactly on the seam plane: as many seam vertices as before.
  std::size_t onSeam = 0;
  for (const Vec3& p : d.mesh.points)
    onSeam += p.x() == 0.0;
  EXPECT_EQ(onSeam, locked);
}

TEST(TileSeam, AWeldOntoATileCornerLeavesNoFinInTheSeamPlane)
{
  // Four solves of one terrain, each off by a few centimetres in z and tessellated its own way
  // (as four Poisson tiles are). Near the corner, a tile's face may have one vertex on the
  // corner line, one on the x plane and one on the y plane. When the y-plane vertex welds to a
  // neighbour's corner vertex (nearer to it than the tile's own corner vertex is), the group
  // takes the corner position and the face then lies in the x plane: a fin that, next to the
  // gap fill's faces, gave a seam edge more than two faces (the non-manifold edges of the 10M
  // district).
  // These tessellations, from a scan of grid offsets, are ones where that happens.
  const Tiling t = twoByTwoTiles();
  for (const auto& c : { std::make_pair(std::array<int, 4>{ 25, 22, 30, 24 }, 11),
         std::make_pair(std::array<int, 4>{ 21, 22, 26, 24 }, 38),
         std::make_pair(std::array<int, 4>{ 37, 17, 42, 19 }, 11) })
  {
    const int shift = c.second;
    TileSurface s[4];
    for (int k = 0; k < 4; ++k)
      s[k] = { c.first[k], 0.0131 * shift * (k + 1), 0.0077 * shift * (3 - k),
        0.03 * ((k * 7 + shift) % 5 - 2) };
    TriangleMesh all;
    std::vector<int> tileOf;
    fourTerrainTiles(t, s, all, tileOf);
    ZipOptions o;
    o.weldTolerance = 0.1;
    const ZipReport r = zipSeams(all, tileOf, t, o);
    EXPECT_GT(r.welded, 0u);
    EXPECT_EQ(r.seamBoundaryEdges, 0u);
    const EdgeStats e = edgeStats(all);
    EXPECT_EQ(e.nonManifold, 0u) << "case shift " << shift;
    EXPECT_EQ(e.badOrientation, 0u) << "case shift " << shift;
    EXPECT_EQ(duplicatePositions(all), 0u);
  }
}
