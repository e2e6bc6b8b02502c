#include "umNormalEstimation.h"
#include "umScreenedPoisson.h"
#include "umPoissonTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>

using umtest::Cloud;

namespace
{
um::PoissonResult run(const Cloud& c, int depth, int threads = 0, double spn = 1.5)
{
  um::PoissonOptions o;
  o.depth = depth;
  o.threads = threads;
  o.samplesPerNode = spn;
  o.outputNormals = true;
  return um::reconstructScreenedPoisson(c.points, c.normals, o);
}

void expectWatertight(const um::TriangleMesh& m)
{
  const umtest::Topology t = umtest::topology(m);
  EXPECT_TRUE(t.closed) << "boundary edges " << t.boundaryEdges << ", non-manifold edges "
                        << t.nonManifoldEdges;
  EXPECT_TRUE(t.oriented);
  EXPECT_TRUE(t.vertexManifold);
  EXPECT_EQ(t.degenerate, 0u);
  EXPECT_GT(t.signedVolume, 0.0) << "faces must be oriented outward";
}
} // namespace

TEST(Poisson, SphereExactNormals)
{
  const Cloud c = umtest::sphere(20000, um::Vec3(0.3, -0.2, 0.1), 1.0);
  for (int depth : { 6, 7 })
  {
    const um::PoissonResult r = run(c, depth);
    ASSERT_GT(r.mesh.triangles.size(), 100u);
    expectWatertight(r.mesh);
    double maxErr = 0;
    for (const um::Vec3& p : r.mesh.points)
    {
      maxErr = std::max(maxErr, std::abs((p - um::Vec3(0.3, -0.2, 0.1)).norm() - 1.0));
    }
    // cube edge 2.2, depth 6 cell = 0.034, depth 7 = 0.017
    EXPECT_LT(maxErr, depth == 6 ? 0.03 : 0.02) << "depth " << depth;
    // output normals point outward
    for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
    {
      const um::Vec3 radial = (r.mesh.points[i] - um::Vec3(0.3, -0.2, 0.1)).normalized();
      ASSERT_GT(r.normals[i].dot(radial), 0.8);
    }
  }
}
