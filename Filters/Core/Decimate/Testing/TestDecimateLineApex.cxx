// DecimateOptions::lineApexRadius on a box whose edges are rounded (quarter cylinders, as a
// Poisson reconstruction rounds a roof edge): the line along the middle of each rounding moves
// onto the sharp edge the two flat sides meet at, and the decimated crease stays there.
#include "umDecimate.h"

#include "../../Measures/Testing/umMeasuresTestMeshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace
{
using um::Vec3;

constexpr double kFillet = 0.1;
// Where the middle of a rounded edge of the unit box lies, on each of its two coordinates.
const double kMid = kFillet * (1 - 1 / std::sqrt(2.0));

// 0 or 1 per coordinate of p when it sits on the middle of a rounding at that side; -1 if not.
int side(double c)
{
  if (std::abs(c - kMid) < 1e-9)
    return 0;
  if (std::abs(c - (1 - kMid)) < 1e-9)
    return 1;
  return -1;
}

const auto sharpEdgeDistance = umtest::unitCubeEdgeDistance;

// The coordinate of p farthest from 0 and 1: its position along a box edge it is near.
double alongEdge(const Vec3& p)
{
  const Vec3 q = p.cwiseMin(Vec3::Ones() - p);
  int k;
  q.maxCoeff(&k);
  return p[k];
}

struct RoundedBox
{
  um::TriangleMesh mesh;
  std::vector<std::array<std::int32_t, 2>> lines; // mesh edges along the middles of the roundings
  std::size_t lineVertices = 0, middleLineVertices = 0;

  RoundedBox()
  {
    umtest::BoxOptions o;
    o.n = 20;
    o.fillet = kFillet;
    mesh = umtest::box(o);
    std::vector<std::uint8_t> on(mesh.points.size(), 0);
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      const Vec3& p = mesh.points[v];
      int sides = 0;
      for (int k = 0; k < 3; ++k)
        sides += side(p[k]) >= 0;
      on[v] = sides == 2;
      lineVertices += on[v];
      middleLineVertices += on[v] && alongEdge(p) >= 0.25 && alongEdge(p) <= 0.75;
    }
    for (const auto& t : mesh.triangles)
      for (int k = 0; k < 3; ++k)
      {
        const std::int32_t a = t[k], b = t[(k + 1) % 3];
        if (a < b && on[a] && on[b])
        {
          // the same rounding: the same two coordinates at the same sides
          bool same = true;
          for (int c = 0; c < 3; ++c)
            same = same && side(mesh.points[a][c]) == side(mesh.points[b][c]);
          if (same)
            lines.push_back({ a, b });
        }
      }
  }
};

um::DecimateOptions apexOptions(const RoundedBox& box, double radius, std::int64_t faces)
{
  um::DecimateOptions opt;
  opt.penalty = um::FeaturePenalty::Lines;
  opt.featureEdges = box.lines;
  opt.lineApexRadius = radius;
  opt.targetFaces = faces;
  // The apex's own moves: the fit's normal term turns the flat faces next to the rounded band a
  // little toward the band's normals (up to 2e-5 at 0.2 from the edge), which "the flat sides do
  // not move" would see.
  opt.fitNormalWeight = 0;
  return opt;
}

// Vertices within tol of a sharp edge, optionally only those in the middle half of their edge
// (with a margin: a vertex moved onto the edge may also shift a little along it).
std::size_t verticesOnSharpEdges(const um::TriangleMesh& m, double tol, bool middle = false)
{
  std::size_t n = 0;
  for (const Vec3& p : m.points)
    n += sharpEdgeDistance(p) <= tol && (!middle || (alongEdge(p) >= 0.24 && alongEdge(p) <= 0.76));
  return n;
}

TEST(DecimateLineApex, LineVerticesMoveOntoTheSharpEdge)
{
  const RoundedBox box;
  ASSERT_GT(box.lines.size(), 100u);
  // no collapse: the output is the input with its line vertices moved
  const std::int64_t all = static_cast<std::int64_t>(box.mesh.triangles.size());
  const um::DecimateResult off = um::decimate(box.mesh, apexOptions(box, 0, all));
  EXPECT_EQ(off.lineVerticesMoved, 0u);
  EXPECT_EQ(verticesOnSharpEdges(off.mesh, 0.01), 0u); // the middles are 0.041 off the edges
  const um::DecimateResult on = um::decimate(box.mesh, apexOptions(box, 4, all));
  // every line vertex but the corners and line ends next to the corner spheres
  EXPECT_GT(on.lineVerticesMoved, box.lineVertices * 8 / 10);
  EXPECT_LE(on.lineVerticesMoved, box.lineVertices);
  // away from the corner spheres every line vertex lands on the sharp edge
  EXPECT_EQ(verticesOnSharpEdges(on.mesh, 0.005, true), box.middleLineVertices);
  // the flat sides do not move
  for (const Vec3& p : on.mesh.points)
    if (sharpEdgeDistance(p) > 0.2)
      EXPECT_TRUE(std::abs(p.minCoeff()) < 1e-12 || std::abs(p.maxCoeff() - 1) < 1e-12);
}

TEST(DecimateLineApex, DecimatedCreaseStaysOnTheSharpEdge)
{
  const RoundedBox box;
  const std::int64_t target = static_cast<std::int64_t>(box.mesh.triangles.size() / 10);
  const um::DecimateResult off = um::decimate(box.mesh, apexOptions(box, 0, target));
  const um::DecimateResult on = um::decimate(box.mesh, apexOptions(box, 4, target));
  ASSERT_LE(on.mesh.triangles.size(), static_cast<std::size_t>(target) + 2);
  EXPECT_EQ(verticesOnSharpEdges(off.mesh, 0.01), 0u);
  // at least the two ends of each of the 12 lines survive, on the sharp edge
  EXPECT_GE(verticesOnSharpEdges(on.mesh, 0.01), 24u);
}

TEST(DecimateLineApex, NegativeRadiusIsRefused)
{
  const RoundedBox box;
  EXPECT_THROW(um::decimate(box.mesh, apexOptions(box, -1, 100)), um::Error);
}
} // namespace
