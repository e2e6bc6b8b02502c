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

namespace
{
// The cube [-1,1]^3 on an n x n grid a face; a point on k of the cube's planes (k = 2: an
// edge, 3: a corner).
int planesAt(const Vec3& p)
{
  int k = 0;
  for (int a = 0; a < 3; ++a)
    k += std::abs(std::abs(p[a]) - 1) < 1e-12;
  return k;
}

// Distance of p from the cube edge its undisplaced position q lies on.
double offEdge(const Vec3& p, const Vec3& q)
{
  double s = 0;
  for (int a = 0; a < 3; ++a)
    if (std::abs(std::abs(q[a]) - 1) < 1e-12)
      s += (p[a] - q[a]) * (p[a] - q[a]);
  return std::sqrt(s);
}

// A coarse cube whose edge (line) vertices are pushed off the edges, the samples of a fine one.
struct DisplacedLines
{
  um::TriangleMesh fine = umtest::subdividedCube(24), coarse = umtest::subdividedCube(4);
  std::vector<Vec3> truth = coarse.points;
  um::FitExtras ex;
  std::vector<std::uint8_t> fixed;
  std::size_t lineVertices = 0;
  DisplacedLines()
  {
    const std::size_t nv = coarse.points.size();
    fixed.assign(nv, 0);
    ex.onLine.assign(nv, 0);
    for (std::size_t v = 0; v < nv; ++v)
    {
      const int k = planesAt(coarse.points[v]);
      fixed[v] = k == 3; // corners
      ex.onLine[v] = k == 2;
      if (k != 2)
        continue;
      ++lineVertices;
      // Inward across the edge by 0.03-0.06, along one of its two faces.
      Vec3 d = Vec3::Zero();
      int first = -1;
      for (int a = 0; a < 3; ++a)
        if (std::abs(std::abs(coarse.points[v][a]) - 1) < 1e-12 && first < 0)
          first = a;
      d[first] = -coarse.points[v][first] * (0.03 + 0.01 * (v % 4));
      coarse.points[v] += d;
    }
    for (const um::Tri& t : coarse.triangles)
      for (int k = 0; k < 3; ++k)
      {
        const std::int32_t a = t[k], b = t[(k + 1) % 3];
        // An edge of the cube: both ends on the same two planes.
        int shared = 0;
        for (int ax = 0; ax < 3; ++ax)
          shared += std::abs(std::abs(truth[a][ax]) - 1) < 1e-12 &&
            std::abs(truth[b][ax] - truth[a][ax]) < 1e-12;
        if (shared == 2 && a < b)
          ex.lineEdges.push_back({ a, b });
      }
    for (const Vec3& p : fine.points)
      if (planesAt(p) >= 2)
        ex.lineSamples.push_back(p);
  }
};
} // namespace

// Line vertices pushed off a box's creases come back onto them with the line fit (across the
// line only: they keep their place along it), and stay where they are without it.
TEST(DecimateFit, LineVerticesComeBackOntoTheCrease)
{
  DisplacedLines s;
  ASSERT_EQ(s.lineVertices, 12u * 3u);
  ASSERT_EQ(s.ex.lineEdges.size(), 12u * 4u);
  um::FitOptions fo;
  fo.iterations = 6;
  um::TriangleMesh fitted = s.coarse;
  const um::FitResult r = um::fitToPoints(fitted, s.fine.points, {}, s.fixed, fo, s.ex);
  EXPECT_GT(r.moved, 0u);
  double worstBefore = 0, worst = 0;
  for (std::size_t v = 0; v < fitted.points.size(); ++v)
  {
    if (!s.ex.onLine[v])
      continue;
    worstBefore = std::max(worstBefore, offEdge(s.coarse.points[v], s.truth[v]));
    worst = std::max(worst, offEdge(fitted.points[v], s.truth[v]));
    // Along the edge: where it was.
    for (int a = 0; a < 3; ++a)
      if (std::abs(std::abs(s.truth[v][a]) - 1) > 1e-12)
        EXPECT_NEAR(fitted.points[v][a], s.truth[v][a], 0.01) << v;
  }
  std::printf("line vertices off the crease: %.4f -> %.4f\n", worstBefore, worst);
  EXPECT_GT(worstBefore, 0.05);
  EXPECT_LT(worst, 0.005);
  for (std::size_t v = 0; v < fitted.points.size(); ++v)
    if (s.fixed[v])
      EXPECT_EQ(fitted.points[v], s.coarse.points[v]) << v;

  // Without the line fit (line vertices fixed, as with FitLines off) they stay bitwise.
  um::TriangleMesh still = s.coarse;
  std::vector<std::uint8_t> fixedLines = s.fixed;
  for (std::size_t v = 0; v < fixedLines.size(); ++v)
    fixedLines[v] |= s.ex.onLine[v];
  um::fitToPoints(still, s.fine.points, {}, fixedLines, fo);
  for (std::size_t v = 0; v < still.points.size(); ++v)
    if (s.ex.onLine[v])
      EXPECT_EQ(still.points[v], s.coarse.points[v]) << v;

  // Bad extras are refused.
  um::FitExtras bad = s.ex;
  bad.onLine.resize(3);
  EXPECT_THROW(um::fitToPoints(fitted, s.fine.points, {}, s.fixed, fo, bad), um::Error);
  bad = s.ex;
  bad.lineEdges.push_back({ 0, static_cast<std::int32_t>(fitted.points.size()) });
  EXPECT_THROW(um::fitToPoints(fitted, s.fine.points, {}, s.fixed, fo, bad), um::Error);
  bad = s.ex;
  bad.sampleWeights.assign(5, 1.f);
  EXPECT_THROW(um::fitToPoints(fitted, s.fine.points, {}, s.fixed, fo, bad), um::Error);
}
