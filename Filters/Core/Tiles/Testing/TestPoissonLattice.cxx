// The Poisson hook the tiles use (PoissonOptions::cubeSize/cubeCentre): the octree lattice is
// where it was asked to be, so neighbouring tiles can share one.
#include "umScreenedPoisson.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace um;

namespace
{
void sphere(std::vector<Vec3>& p, std::vector<Vec3>& n, const Vec3& c)
{
  for (int i = 0; i < 60; ++i)
    for (int j = 1; j < 30; ++j)
    {
      const double th = M_PI * j / 30, ph = 2 * M_PI * i / 60;
      const Vec3 d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
      p.push_back(c + d);
      n.push_back(d);
    }
}

bool onLattice(double x, double origin, double cell)
{
  const double k = (x - origin) / cell;
  return std::abs(k - std::round(k)) < 1e-6;
}
} // namespace

TEST(PoissonLattice, GivenCubePutsTheVerticesOnItsLattice)
{
  std::vector<Vec3> p, n;
  sphere(p, n, Vec3(0.31, 0.17, 0.05));
  PoissonOptions o;
  o.depth = 6;
  o.cubeSize = 4;
  o.cubeCentre = Vec3(0.5, 0.25, 0); // lattice origin (-1.5, -1.75, -2), cell 1/16
  o.threads = 2;
  const PoissonResult r = reconstructScreenedPoisson(p, n, o);
  ASSERT_GT(r.mesh.points.size(), 500u);
  const double cell = 4.0 / 64;
  std::size_t lattice = 0;
  double radius = 0;
  for (const Vec3& v : r.mesh.points)
  {
    const int on =
      onLattice(v.x(), -1.5, cell) + onLattice(v.y(), -1.75, cell) + onLattice(v.z(), -2, cell);
    lattice += on >= 2; // an edge vertex: two coordinates on lattice planes
    radius += (v - Vec3(0.31, 0.17, 0.05)).norm();
  }
  EXPECT_GT(lattice, r.mesh.points.size() * 8 / 10);
  EXPECT_NEAR(radius / r.mesh.points.size(), 1.0, 0.05);
  // The default cube (bounding cube * scale) does not share that lattice.
  PoissonOptions d = o;
  d.cubeSize = 0;
  const PoissonResult q = reconstructScreenedPoisson(p, n, d);
  std::size_t other = 0;
  for (const Vec3& v : q.mesh.points)
    other +=
      onLattice(v.x(), -1.5, cell) + onLattice(v.y(), -1.75, cell) + onLattice(v.z(), -2, cell) >=
      2;
  EXPECT_LT(other, q.mesh.points.size() / 10);
}

TEST(PoissonLattice, ASampleOutsideTheGivenCubeIsAnError)
{
  std::vector<Vec3> p, n;
  sphere(p, n, Vec3(0, 0, 0));
  PoissonOptions o;
  o.depth = 5;
  o.cubeSize = 1.5; // the sphere has radius 1
  EXPECT_THROW(reconstructScreenedPoisson(p, n, o), Error);
}
