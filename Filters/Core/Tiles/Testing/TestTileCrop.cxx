// Exact crop: cut vertices lie on the planes bit for bit, the kept area is the
// rectangle's.
#include "umTileCrop.h"

#include "umGridMesh.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

using namespace um;
using namespace um::tiles;

namespace
{
/// A tilted plane z = 0.3 x + 0.2 y over [x0,x1] x [y0,y1] as an n x n grid of
/// quads.
TriangleMesh tiltedGrid(double x0, double x1, double y0, double y1, int n)
{
  return um::makeGrid(n, n,
    [&](int i, int j)
    {
      const double x = x0 + (x1 - x0) * i / n, y = y0 + (y1 - y0) * j / n;
      return um::Vec3(x, y, 0.3 * x + 0.2 * y);
    });
}

double area(const TriangleMesh& m)
{
  double a = 0;
  for (const Tri& t : m.triangles)
    a += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  return a;
}
} // namespace

TEST(TileCrop, CutVerticesLieExactlyOnThePlanes)
{
  // Grid lines never fall on the cut planes (17 cells over 3.7 m).
  const TriangleMesh m = tiltedGrid(-1.3, 2.4, -0.9, 2.8, 17);
  const double x0 = 0, x1 = 1.5, y0 = 0.25, y1 = 2.0;
  const CropResult r = cropToRectangle(m, x0, x1, y0, y1);
  ASSERT_FALSE(r.mesh.triangles.empty());
  std::size_t cuts = 0;
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    const Vec3& p = r.mesh.points[i];
    EXPECT_TRUE(p.x() >= x0 && p.x() <= x1 && p.y() >= y0 && p.y() <= y1);
    if (r.source[i] < 0)
    {
      ++cuts;
      EXPECT_NE(r.onPlane[i], 0) << "a cut vertex off every plane";
      // And on the surface: z is the plane's.
      EXPECT_NEAR(p.z(), 0.3 * p.x() + 0.2 * p.y(), 1e-12);
    }
    if (r.onPlane[i] & OnMinX)
      EXPECT_EQ(p.x(), x0);
    if (r.onPlane[i] & OnMaxY)
      EXPECT_EQ(p.y(), y1);
  }
  EXPECT_GT(cuts, 40u);
  // Every boundary edge of the crop lies on one cut plane (the input extends
  // past all four).
  std::map<std::pair<int, int>, int> uses;
  for (const Tri& t : r.mesh.triangles)
    for (int k = 0; k < 3; ++k)
      ++uses[{ std::min(t[k], t[(k + 1) % 3]), std::max(t[k], t[(k + 1) % 3]) }];
  std::size_t boundary = 0;
  for (const auto& u : uses)
  {
    EXPECT_LE(u.second, 2);
    if (u.second == 1)
    {
      ++boundary;
      EXPECT_NE(r.onPlane[u.first.first] & r.onPlane[u.first.second], 0);
    }
  }
  EXPECT_GT(boundary, 0u);
  // The kept area is the rectangle's, exactly up to rounding.
  const double expected = (x1 - x0) * (y1 - y0) * std::sqrt(1 + 0.09 + 0.04);
  EXPECT_NEAR(area(r.mesh), expected, 1e-9);
}

TEST(TileCrop, TwoNeighboursTileTheInputWithoutOverlap)
{
  const TriangleMesh m = tiltedGrid(-0.5, 2.5, -0.5, 1.5, 13);
  const CropResult a = cropToRectangle(m, 0, 1, 0, 1);
  const CropResult b = cropToRectangle(m, 1, 2, 0, 1);
  EXPECT_NEAR(area(a.mesh) + area(b.mesh), 2 * std::sqrt(1.13), 1e-9);
  // The same input cut at the same plane gives the same seam vertices on both
  // sides.
  std::vector<Vec3> sa, sb;
  for (std::size_t i = 0; i < a.mesh.points.size(); ++i)
    if (a.onPlane[i] & OnMaxX)
      sa.push_back(a.mesh.points[i]);
  for (std::size_t i = 0; i < b.mesh.points.size(); ++i)
    if (b.onPlane[i] & OnMinX)
      sb.push_back(b.mesh.points[i]);
  auto less = [](const Vec3& p, const Vec3& q)
  { return p.y() < q.y() || (p.y() == q.y() && p.z() < q.z()); };
  std::sort(sa.begin(), sa.end(), less);
  std::sort(sb.begin(), sb.end(), less);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i)
    EXPECT_EQ(sa[i], sb[i]);
}

TEST(TileCrop, ATriangleInACutPlaneIsKeptByOneTileOnly)
{
  // A vertical triangle in the plane x = 1 and one crossing it.
  TriangleMesh m;
  m.points = { Vec3(1, 0.2, 0), Vec3(1, 0.8, 0), Vec3(1, 0.5, 1), Vec3(0.5, 0.5, 0),
    Vec3(1.5, 0.6, 0.1) };
  m.triangles = { { 0, 1, 2 }, { 3, 4, 2 } };
  const CropResult a = cropToRectangle(m, 0, 1, 0, 1);
  const CropResult b = cropToRectangle(m, 1, 2, 0, 1);
  auto inPlane = [](const CropResult& r)
  {
    int n = 0;
    for (const Tri& t : r.mesh.triangles)
      n += r.mesh.points[t[0]].x() == 1 && r.mesh.points[t[1]].x() == 1 &&
        r.mesh.points[t[2]].x() == 1;
    return n;
  };
  EXPECT_EQ(inPlane(a), 0);
  EXPECT_EQ(inPlane(b), 1);
  EXPECT_GE(a.mesh.triangles.size(), 1u); // the crossing one, cut
  EXPECT_GE(b.mesh.triangles.size(), 2u);
}
