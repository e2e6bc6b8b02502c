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
