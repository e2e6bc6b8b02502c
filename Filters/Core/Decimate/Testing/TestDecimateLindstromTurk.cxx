// DecimateCost::LindstromTurk on meshes made in code: a closed sphere (volume, manifoldness, no
// flips, thread-count independence) and a flat open grid (boundary and volume constraints keep
// its area and plane exactly). LT with FeaturePenalty::Lines is in TestDecimateLines.cxx.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace
{
using um::Vec3;

double signedVolume(const um::TriangleMesh& m)
{
  double v = 0;
  for (const auto& t : m.triangles)
    v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]])) / 6.0;
  return v;
}

double area(const um::TriangleMesh& m)
{
  double a = 0;
  for (const auto& t : m.triangles)
    a += 0.5 * umtest::faceNormal(m, t).norm();
  return a;
}

um::DecimateOptions ltOptions(double keep)
{
  um::DecimateOptions opt;
  opt.cost = um::DecimateCost::LindstromTurk;
  opt.ltTwoRing = true; // exact LT (serial); the lazy default has its own test below
  opt.targetReduction = 1 - keep;
  return opt;
}

// A bumpy sphere: the icosphere with its radius modulated, so that the volume is not the
// trivially kept one of a convex round shape.
um::TriangleMesh bumpySphere()
{
  um::TriangleMesh m = umtest::icosphere(5);
  for (auto& p : m.points)
    p *= 1.0 + 0.08 * std::sin(5 * p.x()) * std::cos(4 * p.y() + 1) * std::sin(3 * p.z() + 2);
  return m;
}
} // namespace

TEST(DecimateLindstromTurk, SphereKeepsItsVolumeAtFivePercent)
{
  const um::TriangleMesh in = bumpySphere();
  const double v0 = signedVolume(in);
  const um::DecimateResult lt = um::decimate(in, ltOptions(0.05));
  um::DecimateOptions gh = ltOptions(0.05);
  gh.cost = um::DecimateCost::GarlandHeckbert;
  const um::DecimateResult qe = um::decimate(in, gh);
  const double eLt = std::abs(signedVolume(lt.mesh) - v0) / v0;
  const double eGh = std::abs(signedVolume(qe.mesh) - v0) / v0;
  std::printf("sphere %zu -> %zu (LT) / %zu (GH) faces, relative volume change LT %.2e GH %.2e\n",
    in.triangles.size(), lt.mesh.triangles.size(), qe.mesh.triangles.size(), eLt, eGh);
  EXPECT_LE(lt.mesh.triangles.size(), in.triangles.size() / 20 + 1);
  EXPECT_LT(eLt, 0.005);
  EXPECT_LT(eLt, eGh);
}

TEST(DecimateLindstromTurk, SphereStaysManifoldWithNoFlippedFace)
{
  const um::TriangleMesh in = bumpySphere();
  const um::DecimateResult r = um::decimate(in, ltOptions(0.05));
  const auto st = umtest::edgeStats(r.mesh);
  EXPECT_EQ(st.nonManifold, 0u);
  EXPECT_EQ(st.boundary, 0u);
  EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
  // Star-shaped about the origin: every face must face outwards.
  std::size_t flipped = 0;
  for (const auto& t : r.mesh.triangles)
  {
    const Vec3 c = (r.mesh.points[t[0]] + r.mesh.points[t[1]] + r.mesh.points[t[2]]) / 3.0;
    flipped += umtest::faceNormal(r.mesh, t).dot(c) <= 0;
  }
  EXPECT_EQ(flipped, 0u);
  // Euler characteristic of a sphere.
  const long long V = static_cast<long long>(r.mesh.points.size());
  const long long F = static_cast<long long>(r.mesh.triangles.size());
  EXPECT_EQ(V - F / 2, 2);
}

TEST(DecimateLindstromTurk, ResultDoesNotDependOnThreadsOrPartitions)
{
  const um::TriangleMesh in = bumpySphere();
  um::DecimateOptions opt = ltOptions(0.05);
  opt.threads = 1;
  const um::DecimateResult a = um::decimate(in, opt);
  opt.threads = 3;
  opt.partitions = 4; // LT is serial: ignored
  const um::DecimateResult b = um::decimate(in, opt);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
}

TEST(DecimateLindstromTurk, FlatGridKeepsItsPlaneAndArea)
{
  // Flat open grid: the volume row keeps every vertex in the plane, the boundary rows keep the
  // area vector, so the area stays (to rounding) although border vertices move.
  const um::TriangleMesh in = umtest::grid(40, 30, 4.0, 3.0, [](double, double) { return 0.0; });
  const um::DecimateResult r = um::decimate(in, ltOptions(0.05));
  EXPECT_LT(r.mesh.triangles.size(), in.triangles.size() / 10);
  double zMax = 0;
  for (const auto& p : r.mesh.points)
    zMax = std::max(zMax, std::abs(p.z()));
  EXPECT_LE(zMax, 1e-12);
  EXPECT_NEAR(area(r.mesh), 12.0, 1e-9);
  EXPECT_EQ(umtest::edgeStats(r.mesh).nonManifold, 0u);
  EXPECT_EQ(umtest::orientationConflicts(r.mesh), 0u);
}

TEST(DecimateLindstromTurk, BadWeightsAreRefused)
{
  const um::TriangleMesh in = umtest::icosphere(2);
  um::DecimateOptions opt = ltOptions(0.5);
  opt.ltVolumeWeight = -1;
  EXPECT_THROW(um::decimate(in, opt), um::Error);
  opt.ltVolumeWeight = 0.5;
  opt.ltBoundaryWeight = std::nan("");
  EXPECT_THROW(um::decimate(in, opt), um::Error);
}

TEST(DecimateLindstromTurk, LazyUpdatesKeepTheVolumeAndIgnoreTheThreadCount)
{
  // Lazy updates take the parallel phase: 4 ranges with frozen borders, then the serial pass.
  const um::TriangleMesh in = bumpySphere();
  const double v0 = signedVolume(in);
  um::DecimateOptions opt = ltOptions(0.05);
  opt.ltTwoRing = false;
  opt.partitions = 4;
  opt.threads = 1;
  const um::DecimateResult a = um::decimate(in, opt);
  opt.threads = 3;
  const um::DecimateResult b = um::decimate(in, opt);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
  EXPECT_EQ(a.mesh.points, b.mesh.points);
  EXPECT_LE(a.mesh.triangles.size(), in.triangles.size() / 20 + 1);
  EXPECT_LT(std::abs(signedVolume(a.mesh) - v0) / v0, 0.005);
  EXPECT_EQ(umtest::edgeStats(a.mesh).nonManifold, 0u);
  EXPECT_EQ(umtest::orientationConflicts(a.mesh), 0u);
}
