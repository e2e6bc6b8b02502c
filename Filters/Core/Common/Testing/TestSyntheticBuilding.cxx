#include "umSyntheticBuilding.h"

#include <gtest/gtest.h>

#include <map>

namespace
{
double SignedVolume(const um::TriangleMesh& m)
{
  double v = 0;
  for (const um::Tri& t : m.triangles)
  {
    v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
  }
  return v;
}
}

TEST(SyntheticBuilding, OutwardFacingAndVolumeAsBuilt)
{
  um::BuildingShape s;
  const um::TriangleMesh m = um::makeSyntheticBuilding(s);
  // Closed apart from the missing floor: the divergence theorem with the floor (z = 0) adding no
  // volume term gives the exact volume, minus the window recesses.
  const double box = s.width * s.depth * s.wallHeight;
  const double roof = 0.5 * s.depth * s.roofHeight * s.width;
  const double recesses =
    2.0 * s.windowColumns * s.windowRows * s.windowWidth * s.windowHeight * s.recess;
  EXPECT_NEAR(SignedVolume(m), box + roof - recesses, 1e-9);
}

// A closed surface's area-weighted normals sum to zero; without the floor they sum to the floor's
// area times +z.
TEST(SyntheticBuilding, FloorClosesTheSurface)
{
  um::BuildingShape s;
  for (bool floor : { false, true })
  {
    s.floor = floor;
    const um::TriangleMesh m = um::makeSyntheticBuilding(s);
    um::Vec3 sum = um::Vec3::Zero();
    for (const um::Tri& t : m.triangles)
    {
      sum += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]);
    }
    const double open = floor ? 0.0 : s.width * s.depth;
    EXPECT_NEAR((sum - um::Vec3(0, 0, open)).norm(), 0.0, 1e-9) << "floor " << floor;
  }
  s.floor = false;
  const std::size_t open = um::makeSyntheticBuilding(s).triangles.size();
  s.floor = true;
  EXPECT_EQ(um::makeSyntheticBuilding(s).triangles.size(), open + 2);
}

TEST(SyntheticBuilding, WindowSpansAreTheRecesses)
{
  um::BuildingShape s;
  const auto cols = um::windowColumnSpans(s), rows = um::windowRowSpans(s);
  ASSERT_EQ(cols.size(), std::size_t(s.windowColumns));
  ASSERT_EQ(rows.size(), std::size_t(s.windowRows));
  EXPECT_NEAR(cols[0][0], 0.5 * s.width / s.windowColumns - 0.5 * s.windowWidth, 1e-12);
  EXPECT_NEAR(cols[0][1] - cols[0][0], s.windowWidth, 1e-12);
  EXPECT_NEAR(
    rows.back()[1], s.wallHeight - 0.5 * s.wallHeight / s.windowRows + 0.5 * s.windowHeight, 1e-12);
  // Each opening's outer rectangle is among the building's sharp edges.
  const auto edges = um::syntheticBuildingEdges(s);
  const um::Vec3 a(cols[1][0], 0, rows[0][0]), b(cols[1][1], 0, rows[0][0]);
  bool found = false;
  for (const auto& e : edges)
    found = found || ((e[0] - a).norm() < 1e-12 && (e[1] - b).norm() < 1e-12);
  EXPECT_TRUE(found);
}

TEST(SyntheticBuilding, SamplingIsDeterministicAndDenseAsAsked)
{
  const um::TriangleMesh m = um::makeSyntheticBuilding();
  const um::PointCloud a = um::sampleSurface(m, 0.1, 0.01, 7);
  const um::PointCloud b = um::sampleSurface(m, 0.1, 0.01, 7);
  ASSERT_EQ(a.points.size(), b.points.size());
  EXPECT_EQ(a.points.front(), b.points.front());
  EXPECT_EQ(a.points.back(), b.points.back());
  double area = 0;
  for (const um::Tri& t : m.triangles)
  {
    area += 0.5 * (m.points[t[1]] - m.points[t[0]]).cross(m.points[t[2]] - m.points[t[0]]).norm();
  }
  EXPECT_NEAR(static_cast<double>(a.points.size()), area / 0.01, 2.0);
  EXPECT_THROW(um::sampleSurface(m, 0.0, 0.0, 1), um::Error);
}

TEST(SyntheticBuilding, RejectsImpossibleShapes)
{
  um::BuildingShape s;
  s.windowColumns = 20; // wider than the wall
  EXPECT_THROW(um::makeSyntheticBuilding(s), um::Error);
}
