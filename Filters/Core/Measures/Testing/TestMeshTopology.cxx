#include "umMeshTopology.h"

#include "umMeasuresTestMeshes.h"

#include <gtest/gtest.h>

#include <cmath>

TEST(MeshTopology, ClosedBoxHasOnlyInteriorEdges)
{
  umtest::BoxOptions o;
  o.n = 3;
  const um::TriangleMesh m = umtest::box(o);
  ASSERT_EQ(m.points.size(), 6u * 9u + 2u);
  const um::MeshTopology t = um::buildTopology(m, 2);
  EXPECT_EQ(t.edges.size(), 3 * m.triangles.size() / 2);
  for (std::size_t e = 0; e < t.edges.size(); ++e)
  {
    EXPECT_EQ(t.edgeFaceCount[e], 2);
    EXPECT_LT(t.edges[e][0], t.edges[e][1]);
  }
  // Two axis edges of h and one diagonal of h*sqrt(2) per triangle pair: mean (2 + sqrt 2)/3 h.
  EXPECT_NEAR(t.meanEdgeLength, (2.0 + std::sqrt(2.0)) / 3.0 / 3.0, 1e-12);
  EXPECT_EQ(t.vertexFaceOffset.back(), 3 * m.triangles.size());
}

TEST(MeshTopology, OpenBoxRimIsBoundary)
{
  umtest::BoxOptions o;
  o.n = 4;
  o.openTop = true;
  const um::MeshTopology t = um::buildTopology(umtest::box(o));
  std::size_t boundary = 0;
  for (std::uint8_t c : t.edgeFaceCount)
  {
    boundary += c == 1;
  }
  EXPECT_EQ(boundary, 16u); // 4 sides of 4 edges
}

TEST(MeshTopology, NonManifoldEdgeIsCounted)
{
  um::TriangleMesh m;
  m.points = { um::Vec3(0, 0, 0), um::Vec3(1, 0, 0), um::Vec3(0, 1, 0), um::Vec3(0, -1, 0),
    um::Vec3(0, 0, 1) };
  m.triangles = { { 0, 1, 2 }, { 1, 0, 3 }, { 0, 1, 4 } };
  const um::MeshTopology t = um::buildTopology(m);
  std::size_t nonManifold = 0;
  for (std::uint8_t c : t.edgeFaceCount)
  {
    nonManifold += c == 3;
  }
  EXPECT_EQ(nonManifold, 1u);
}
