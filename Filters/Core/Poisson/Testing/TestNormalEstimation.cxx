#include "umNormalEstimation.h"
#include "umPoissonTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace
{
// a tilted plane patch with slight deterministic jitter in-plane
umtest::Cloud plane(const um::Vec3& n, const um::Vec3& offset, int m, double step)
{
  umtest::Cloud c;
  const um::Vec3 nn = n.normalized();
  const um::Vec3 u = nn.unitOrthogonal(), v = nn.cross(u);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jit(-0.3, 0.3);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
    {
      c.points.push_back(offset + (i + jit(rng)) * step * u + (j + jit(rng)) * step * v);
      c.normals.push_back(nn);
    }
  return c;
}

// a flat-roofed "building": roof z = 10 on [0,20]x[0,10], four walls down to z = 0
umtest::Cloud building(double step)
{
  umtest::Cloud c;
  const double W = 20, H = 10, Z = 10;
  for (double x = 0; x <= W + 1e-9; x += step)
    for (double y = 0; y <= H + 1e-9; y += step)
    {
      c.points.push_back({ x, y, Z });
      c.normals.push_back({ 0, 0, 1 });
    }
  for (double z = step; z < Z - 1e-9; z += step)
  {
    for (double x = 0; x <= W + 1e-9; x += step)
    {
      c.points.push_back({ x, -0.0, z });
      c.normals.push_back({ 0, -1, 0 });
      c.points.push_back({ x, H, z });
      c.normals.push_back({ 0, 1, 0 });
    }
    for (double y = step; y < H - 1e-9; y += step)
    {
      c.points.push_back({ 0, y, z });
      c.normals.push_back({ -1, 0, 0 });
      c.points.push_back({ W, y, z });
      c.normals.push_back({ 1, 0, 0 });
    }
  }
  return c;
}
} // namespace

TEST(PoissonNormals, PlaneAgreesWithTruth)
{
  const um::Vec3 n(0.3, -0.2, 1.0);
  const umtest::Cloud c = plane(n, um::Vec3(5e5, 5e6, 30), 40, 0.25); // UTM-sized offset
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, um::NormalOptions{});
  ASSERT_EQ(est.size(), c.points.size());
  for (std::size_t i = 0; i < est.size(); ++i)
  {
    EXPECT_NEAR(est[i].norm(), 1.0, 1e-12);
    EXPECT_GT(est[i].dot(n.normalized()), std::cos(1.0 * M_PI / 180)) << i; // < 1 degree, up
  }
}

TEST(PoissonNormals, SphereAgreesWithTruthWhenPropagated)
{
  const umtest::Cloud c = umtest::sphere(5000, um::Vec3(1, 2, 3), 2.0);
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Propagate;
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, o);
  double worst = 1;
  for (std::size_t i = 0; i < est.size(); ++i)
  {
    worst = std::min(worst, est[i].dot(c.normals[i]));
  }
  EXPECT_GT(worst, std::cos(3.0 * M_PI / 180)); // consistent outward, within 3 degrees
}

TEST(PoissonNormals, ViewpointOrientation)
{
  const umtest::Cloud c = umtest::sphere(2000, um::Vec3(0, 0, 0), 1.0);
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Viewpoint;
  o.viewpoint = um::Vec3(0, 0, 0); // the centre: every normal must point inward
  const std::vector<um::Vec3> est = um::estimateNormals(c.points, o);
  for (std::size_t i = 0; i < est.size(); ++i)
  {
    ASSERT_LT(est[i].dot(c.normals[i]), -0.99);
  }
}

TEST(PoissonNormals, UpFlipsDownPointingRoofNormals)
{
  umtest::Cloud c = plane(um::Vec3(0.1, 0.05, 1), um::Vec3(100, 200, 10), 30, 0.3);
  std::vector<um::Vec3> n = c.normals;
  for (std::size_t i = 0; i < n.size(); i += 3)
  {
    n[i] = -n[i]; // a third of the roof normals point down
  }
  n[4] *= 7.0;                                             // not unit
  n[5] = um::Vec3::Zero();                                 // missing
  n[6] = um::Vec3(std::numeric_limits<double>::quiet_NaN(), 0, 0); // invalid
  um::orientNormals(c.points, n, um::NormalOptions{});
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    EXPECT_NEAR(n[i].norm(), 1.0, 1e-12);
    EXPECT_GT(n[i].dot(c.normals[i]), 0.999) << i;
  }
}

TEST(PoissonNormals, UpOrientsWallsOutward)
{
  const umtest::Cloud c = building(0.5);
  std::vector<um::Vec3> n = c.normals;
  for (std::size_t i = 0; i < n.size(); i += 2)
  {
    n[i] = -n[i];
  }
  um::orientNormals(c.points, n, um::NormalOptions{});
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < n.size(); ++i)
  {
    wrong += n[i].dot(c.normals[i]) < 0.9;
  }
  // corners/edges (where roof and wall meet) may be ambiguous; the walls are outward
  EXPECT_LT(wrong, n.size() / 100) << wrong << " of " << n.size();
}

TEST(PoissonNormals, DeterministicAcrossThreads)
{
  const umtest::Cloud c = umtest::sphere(3000, um::Vec3(0, 0, 0), 1.0);
  um::NormalOptions o;
  o.orientation = um::NormalOrientation::Propagate;
  o.threads = 1;
  const std::vector<um::Vec3> a = um::estimateNormals(c.points, o);
  o.threads = 2;
  const std::vector<um::Vec3> b = um::estimateNormals(c.points, o);
  EXPECT_EQ(a, b);
}

TEST(PoissonNormals, BadInputThrows)
{
  const umtest::Cloud c = umtest::sphere(100, um::Vec3(0, 0, 0), 1.0);
  std::vector<um::Vec3> n(c.points.size() - 1, um::Vec3(0, 0, 1));
  EXPECT_THROW(um::orientNormals(c.points, n, um::NormalOptions{}), um::Error);
  std::vector<um::Vec3> p = c.points;
  p[3].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(um::estimateNormals(p, um::NormalOptions{}), um::Error);
  EXPECT_THROW(um::estimateNormals({ um::Vec3(0, 0, 0), um::Vec3(1, 0, 0) }, um::NormalOptions{}),
    um::Error);
  um::NormalOptions o;
  o.neighbours = 2;
  EXPECT_THROW(um::estimateNormals(c.points, o), um::Error);
}
