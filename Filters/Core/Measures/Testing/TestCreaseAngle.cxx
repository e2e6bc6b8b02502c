#include "umCreaseAngle.h"

#include "umMeasuresTestMeshes.h"

#include <gtest/gtest.h>

namespace
{
um::SharpEdgeSet classify(const um::TriangleMesh& m, double threshold, double radiusInSpacings)
{
  const um::MeshTopology t = um::buildTopology(m);
  return um::classifyEdges(m, t, threshold, radiusInSpacings * t.meanEdgeLength, 2);
}
}

TEST(CreaseAngle, CubeEdgeIsNinetyDegreesFaceIsFlat)
{
  umtest::BoxOptions o;
  o.n = 8;
  const um::TriangleMesh m = umtest::box(o);
  const um::MeshTopology t = um::buildTopology(m);
  const um::SharpEdgeSet s = um::classifyEdges(m, t, 30, t.meanEdgeLength, 1);
  std::size_t crease = 0, flat = 0;
  for (std::size_t e = 0; e < t.edges.size(); ++e)
  {
    const um::Vec3 mid = 0.5 * (m.points[t.edges[e][0]] + m.points[t.edges[e][1]]);
    int onSide = 0, inner = 0; // coordinates at 0 or 1; coordinates in (0.2, 0.8)
    for (int k = 0; k < 3; ++k)
    {
      onSide += std::abs(mid[k]) < 1e-12 || std::abs(mid[k] - 1) < 1e-12;
      inner += mid[k] > 0.2 && mid[k] < 0.8;
    }
    if (onSide == 2 && inner == 1)
    {
      EXPECT_NEAR(s.midpointAngle[e], 90.0, 1e-6) << "cube edge at " << mid.transpose();
      ++crease;
    }
    else if (onSide == 1 && inner == 2)
    {
      EXPECT_NEAR(s.midpointAngle[e], 0.0, 1e-9) << "face edge at " << mid.transpose();
      ++flat;
    }
  }
  EXPECT_EQ(crease, 12u * 4u);
  EXPECT_GT(flat, 100u);
  EXPECT_EQ(s.boundary.size(), 0u);
  EXPECT_GE(s.sharp.size(), 12u * 8u);
}

TEST(CreaseAngle, WideFilletHasNoSharpEdge)
{
  umtest::BoxOptions o;
  o.n = 30;
  const double spacing = (2.0 + std::sqrt(2.0)) / 3.0 / 30.0;
  o.fillet = 6 * spacing;
  const um::SharpEdgeSet s = classify(umtest::box(o), 20, 1.0);
  EXPECT_EQ(s.sharp.size(), 0u);
}

TEST(CreaseAngle, CrestSamplesLieOnTheCubeEdges)
{
  umtest::BoxOptions o;
  o.n = 10;
  const um::TriangleMesh m = umtest::box(o);
  const um::MeshTopology t = um::buildTopology(m);
  const double s = t.meanEdgeLength;
  const um::SharpEdgeSet e = um::classifyEdges(m, t, 30, s, 2);
  const std::vector<um::Vec3> crest = um::creaseSamples(m, t, e, 30, s, 0.5 * s, 0.5 * s, 2);
  ASSERT_GT(crest.size(), 12u * 10u);
  // Crest samples lie on the cube edges or, on the diagonals that end there, within a quarter
  // spacing (the maximum test removes the rest of the band beside the crease).
  const auto edgeDistance = umtest::unitCubeEdgeDistance;
  std::size_t onEdge = 0;
  for (const um::Vec3& p : crest)
  {
    EXPECT_LE(edgeDistance(p), 0.25 * s) << p.transpose();
    onEdge += edgeDistance(p) < 1e-9;
  }
  EXPECT_EQ(onEdge, 12u * 10u * 2u); // two samples per cube-edge segment of 1/10 (> s/2)
  // Crest vertices: exactly the vertices on the cube edges.
  const std::vector<std::int32_t> v = um::creaseVertices(m, t, e, 30, s, 0.5 * s, 2);
  EXPECT_EQ(v.size(), 12u * 9u + 8u);
  for (std::int32_t i : v)
  {
    EXPECT_LT(edgeDistance(m.points[i]), 1e-9);
  }
}
