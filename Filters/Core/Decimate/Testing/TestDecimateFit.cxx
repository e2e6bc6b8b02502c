// The final fit of the decimator (DecimateOptions::fitIterations, umDecimateFit.h) on meshes made
// in code: a bumpy open grid and a sphere decimated to 5% come closer to their input, locked
// vertices stay bitwise, nothing flips, the boundary stays, and the result does not depend on
// the thread count.
#include "umDecimate.h"
#include "umDecimateFit.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace
{
using um::Vec3;

// Mean distance from the input's points to the output (brute force).
double meanDistance(const um::TriangleMesh& in, const um::TriangleMesh& out)
{
  double sum = 0;
  for (const Vec3& p : in.points)
  {
    double best = 1e300;
    for (const um::Tri& t : out.triangles)
      best = std::min(
        best, umtest::pointTriangleDist2(p, out.points[t[0]], out.points[t[1]], out.points[t[2]]));
    sum += std::sqrt(best);
  }
  return sum / double(in.points.size());
}

um::TriangleMesh bumpyGrid()
{
  return umtest::grid(60, 60, 1.0, 1.0,
    [](double x, double y) { return 0.04 * std::sin(9 * x) * std::cos(7 * y) + 0.02 * x * x; });
}

um::DecimateOptions options(int fit)
{
  um::DecimateOptions opt;
  opt.targetReduction = 0.95;
  opt.fitIterations = fit;
  return opt;
}

// The fit changes positions only: same triangles; no face turns over against the unfitted one.
void expectSameConnectivityNoFlip(const um::DecimateResult& a, const um::DecimateResult& b)
{
  ASSERT_EQ(a.mesh.triangles, b.mesh.triangles);
  ASSERT_EQ(a.mesh.points.size(), b.mesh.points.size());
  for (const um::Tri& t : a.mesh.triangles)
  {
    const Vec3 na = umtest::faceNormal(a.mesh, t), nb = umtest::faceNormal(b.mesh, t);
    EXPECT_GT(na.dot(nb), 0.5 * na.norm() * nb.norm()); // within 60 degrees
    EXPECT_GT(nb.norm(), 0);
  }
}
} // namespace

TEST(DecimateFit, BumpyGridComesCloserKeepsBoundary)
{
  const um::TriangleMesh in = bumpyGrid();
  const um::DecimateResult plain = um::decimate(in, options(0));
  const um::DecimateResult fit = um::decimate(in, options(3));
  EXPECT_EQ(plain.fitMoved, 0u);
  EXPECT_GT(fit.fitMoved, 0u);
  expectSameConnectivityNoFlip(plain, fit);
  const double d0 = meanDistance(in, plain.mesh), d1 = meanDistance(in, fit.mesh);
  std::printf("bumpy grid 5%%: mean distance %.6g -> %.6g (moved %zu, refused %zu)\n", d0, d1,
    fit.fitMoved, fit.fitRefused);
  EXPECT_LT(d1, 0.95 * d0);
  const auto e0 = umtest::edgeStats(in), e1 = umtest::edgeStats(fit.mesh);
  EXPECT_GT(e1.boundary, 0u);
  EXPECT_EQ(umtest::edgeStats(plain.mesh).boundary, e1.boundary);
  EXPECT_EQ(e1.nonManifold, 0u);
  EXPECT_EQ(e0.nonManifold, 0u);
}

TEST(DecimateFit, SphereComesCloserSameForAnyThreadCount)
{
  const um::TriangleMesh in = umtest::icosphere(5);
  const um::DecimateResult plain = um::decimate(in, options(0));
  um::DecimateOptions o1 = options(3), o2 = options(3);
  o1.threads = 1;
  o2.threads = 2;
  const um::DecimateResult f1 = um::decimate(in, o1), f2 = um::decimate(in, o2);
  expectSameConnectivityNoFlip(plain, f1);
  ASSERT_EQ(f1.mesh.points.size(), f2.mesh.points.size());
  for (std::size_t i = 0; i < f1.mesh.points.size(); ++i)
    ASSERT_EQ(f1.mesh.points[i], f2.mesh.points[i]) << i; // bitwise
  const double d0 = meanDistance(in, plain.mesh), d1 = meanDistance(in, f1.mesh);
  std::printf("sphere 5%%: mean distance %.6g -> %.6g\n", d0, d1);
  EXPECT_LT(d1, 0.95 * d0);
}

TEST(DecimateFit, LockedVerticesDoNotMove)
{
  const um::TriangleMesh in = bumpyGrid();
  um::DecimateOptions opt = options(3);
  opt.lockedMask.assign(in.points.size(), 0);
  std::size_t locked = 0;
  for (std::size_t i = 0; i < in.points.size(); ++i)
    if (in.points[i].x() < 0.25)
    {
      opt.lockedMask[i] = 1;
      ++locked;
    }
  const um::DecimateResult r = um::decimate(in, opt);
  ASSERT_GT(r.fitMoved, 0u);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < r.mesh.points.size(); ++i)
  {
    const std::int32_t a = r.sourceA[i];
    if (opt.lockedMask[a] && r.sourceB[i] == a)
    {
      ++seen;
      EXPECT_EQ(r.mesh.points[i], in.points[a]) << i; // bitwise
    }
  }
  EXPECT_EQ(seen, locked);
}

// fitToPoints alone: a flat grid below a plane of samples rises toward it; the fixed vertex stays.
TEST(DecimateFit, FitToPointsMovesTowardSamples)
{
  um::TriangleMesh m = umtest::grid(4, 4, 1.0, 1.0, [](double, double) { return 0.0; });
  std::vector<Vec3> samples;
  for (int j = 0; j <= 20; ++j)
    for (int i = 0; i <= 20; ++i)
      samples.emplace_back(i / 20.0, j / 20.0, 0.01);
  std::vector<std::uint8_t> fixed(m.points.size(), 0);
  fixed[12] = 1; // the centre (2,2)
  um::FitOptions fo;
  fo.iterations = 20;
  const um::FitResult r = um::fitToPoints(m, samples, {}, fixed, fo);
  EXPECT_GT(r.meanSquaredBefore, r.meanSquaredLastRound);
  EXPECT_EQ(m.points[12], Vec3(0.5, 0.5, 0.0));
  for (std::size_t v = 0; v < m.points.size(); ++v)
  {
    if (v == 12)
      continue;
    EXPECT_GT(m.points[v].z(), 0.005) << v;
    EXPECT_LT(m.points[v].z(), 0.02) << v;
    // Flat samples pull along the normal only: the vertices stay near their grid positions
    // (the tilt around the fixed centre gives the planes a small tangential part).
    EXPECT_NEAR(m.points[v].x(), (v % 5) / 4.0, 0.01) << v;
  }
  EXPECT_THROW(um::fitToPoints(m, samples, {}, std::vector<std::uint8_t>(3), fo), um::Error);
}

// A jittered sphere: the fit follows noisy points, yet no face turns away from the surface it
// samples (the turn limit of the fit), at two levels.
TEST(DecimateFit, JitteredSphereDoesNotFold)
{
  um::TriangleMesh s = umtest::icosphere(5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> noise(-0.003, 0.003);
  for (auto& p : s.points)
    p += Vec3(noise(rng), noise(rng), noise(rng));
  for (const double keep : { 0.2, 0.05 })
  {
    um::DecimateOptions opt = options(3);
    opt.targetReduction = 1 - keep;
    opt.partitions = 1;
    const um::DecimateResult r = um::decimate(s, opt);
    ASSERT_GT(r.fitMoved, 0u);
    for (const um::Tri& t : r.mesh.triangles)
    {
      const Vec3 c = (r.mesh.points[t[0]] + r.mesh.points[t[1]] + r.mesh.points[t[2]]) / 3.0;
      EXPECT_GT(umtest::faceNormal(r.mesh, t).normalized().dot(c.normalized()), 0.0) << keep;
    }
  }
}
