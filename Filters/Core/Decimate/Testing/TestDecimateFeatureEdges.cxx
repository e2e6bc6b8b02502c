// um::dihedralFeatureEdges on a subdivided cube made in code: its 12 edges (dihedral 90 degrees)
// are the sharp edges, n mesh edges each; the face diagonals are flat.
#include "umDecimateFeatureEdges.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace
{
constexpr int kN = 4;

// On a cube edge: two coordinates at +-1.
bool onCubeEdge(const um::Vec3& p)
{
  int at = 0;
  for (int i = 0; i < 3; ++i)
  {
    at += std::abs(std::abs(p[i]) - 1.0) < 1e-12;
  }
  return at >= 2;
}

std::vector<std::uint8_t> maskXPlus(const um::TriangleMesh& m)
{
  std::vector<std::uint8_t> mask(m.points.size(), 0);
  for (std::size_t i = 0; i < m.points.size(); ++i)
  {
    mask[i] = m.points[i].x() > 1 - 1e-12;
  }
  return mask;
}
} // namespace

TEST(DecimateFeatureEdges, AllSharpFindsTheTwelveCubeEdges)
{
  const um::TriangleMesh m = umtest::subdividedCube(kN);
  um::FeatureEdgeOptions o;
  o.mask = um::FeatureEdgeMask::None;
  o.minEdges = 1;
  const auto edges = um::dihedralFeatureEdges(m, {}, o);
  ASSERT_EQ(edges.size(), 12u * kN);
  for (std::size_t i = 0; i < edges.size(); ++i)
  {
    EXPECT_LT(edges[i][0], edges[i][1]);
    EXPECT_TRUE(onCubeEdge(m.points[edges[i][0]]) && onCubeEdge(m.points[edges[i][1]]));
    if (i > 0)
    {
      EXPECT_TRUE(edges[i - 1] < edges[i]);
    }
  }
  o.angleDeg = 91; // the cube's creases are 90 degrees
  EXPECT_TRUE(um::dihedralFeatureEdges(m, {}, o).empty());
}

TEST(DecimateFeatureEdges, MaskRules)
{
  const um::TriangleMesh m = umtest::subdividedCube(kN);
  const std::vector<std::uint8_t> mask = maskXPlus(m);
  um::FeatureEdgeOptions o;
  o.minEdges = 1;
  // Both ends on x = +1: the four cube edges around that face.
  o.mask = um::FeatureEdgeMask::Both;
  const auto both = um::dihedralFeatureEdges(m, mask, o);
  EXPECT_EQ(both.size(), 4u * kN);
  for (const auto& e : both)
  {
    EXPECT_TRUE(mask[e[0]] && mask[e[1]]);
  }
  // One end: also the first mesh edge of each of the four cube edges leaving that face.
  o.mask = um::FeatureEdgeMask::One;
  EXPECT_EQ(um::dihedralFeatureEdges(m, mask, o).size(), 4u * kN + 4u);
  // A mask of the wrong size is refused when it is read, ignored when it is not.
  o.mask = um::FeatureEdgeMask::Both;
  EXPECT_THROW(um::dihedralFeatureEdges(m, {}, o), um::Error);
  o.mask = um::FeatureEdgeMask::None;
  EXPECT_EQ(um::dihedralFeatureEdges(m, std::vector<std::uint8_t>(3, 1), o).size(), 12u * kN);
}

TEST(DecimateFeatureEdges, ShortPiecesAreDropped)
{
  const um::TriangleMesh m = umtest::subdividedCube(kN);
  const std::vector<std::uint8_t> mask = maskXPlus(m);
  um::FeatureEdgeOptions o;
  o.mask = um::FeatureEdgeMask::Both;
  o.minEdges = 4 * kN; // the loop around x = +1 is one piece of 4n edges
  EXPECT_EQ(um::dihedralFeatureEdges(m, mask, o).size(), 4u * kN);
  o.minEdges = 4 * kN + 1;
  EXPECT_TRUE(um::dihedralFeatureEdges(m, mask, o).empty());
  // One end: four stubs of one edge each join the loop, one piece of 4n + 4.
  o.mask = um::FeatureEdgeMask::One;
  o.minEdges = 4 * kN + 4;
  EXPECT_EQ(um::dihedralFeatureEdges(m, mask, o).size(), 4u * kN + 4u);
}

// A grid with two ridges along y: at x = 1/3 the slope goes from 0 to 1 (45 degrees), at
// x = 2/3 from 1 to tan(80 deg) (35 degrees); 30 mesh edges each.
TEST(DecimateFeatureEdges, MaxEdgesKeepsTheSharpest)
{
  const double s2 = std::tan(80.0 * M_PI / 180.0);
  const um::TriangleMesh m = umtest::grid(30, 30, 1.0, 1.0,
    [&](double x, double)
    {
      const double a = 1.0 / 3, b = 2.0 / 3;
      return x <= a ? 0.0 : x <= b ? x - a : (b - a) + s2 * (x - b);
    });
  um::FeatureEdgeOptions o;
  o.mask = um::FeatureEdgeMask::None;
  o.angleDeg = 20;
  o.minEdges = 1;
  EXPECT_EQ(um::dihedralFeatureEdges(m, {}, o).size(), 60u);
  o.maxEdges = 45; // room for the 45-degree ridge only
  const auto sharp = um::dihedralFeatureEdges(m, {}, o);
  EXPECT_GE(sharp.size(), 30u);
  EXPECT_LE(sharp.size(), 45u);
  std::size_t onFirst = 0;
  for (const auto& e : sharp)
  {
    onFirst += std::abs(m.points[e[0]].x() - 1.0 / 3) < 1e-9 &&
      std::abs(m.points[e[1]].x() - 1.0 / 3) < 1e-9;
  }
  EXPECT_EQ(onFirst, 30u);
  // minEdges counts after the cap: pieces of the 35-degree ridge shorter than 20 are dropped.
  o.minEdges = 20;
  EXPECT_EQ(um::dihedralFeatureEdges(m, {}, o).size(), 30u);
  o.maxEdges = 60;
  EXPECT_EQ(um::dihedralFeatureEdges(m, {}, o).size(), 60u);
}
