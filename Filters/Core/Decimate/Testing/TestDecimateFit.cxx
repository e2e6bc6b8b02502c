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
#include <set>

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

// Sample weights: marked samples 0.01 above a flat grid, the others 0.01 below, interleaved;
// equal weights leave the grid in the middle, weight 4 lifts it to about (4 - 1) / 5 * 0.01.
TEST(DecimateFit, WeightedSamplesPullHarder)
{
  std::vector<Vec3> samples;
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i <= 40; ++i)
      samples.emplace_back(i / 40.0, j / 40.0, (i + j) % 2 ? 0.01 : -0.01);
  um::FitExtras ex;
  for (const Vec3& p : samples)
    ex.sampleWeights.push_back(p.z() > 0 ? 4.f : 1.f);
  um::FitOptions fo;
  fo.iterations = 20;
  um::TriangleMesh flat = umtest::grid(4, 4, 1.0, 1.0, [](double, double) { return 0.0; });
  um::TriangleMesh same = flat, weighted = flat;
  um::fitToPoints(same, samples, {}, {}, fo);
  um::fitToPoints(weighted, samples, {}, {}, fo, ex);
  for (std::size_t v = 0; v < flat.points.size(); ++v)
  {
    EXPECT_NEAR(same.points[v].z(), 0.0, 0.0015) << v;
    EXPECT_NEAR(weighted.points[v].z(), 0.006, 0.0015) << v;
  }
  ex.sampleWeights.resize(7);
  EXPECT_THROW(um::fitToPoints(weighted, samples, {}, {}, fo, ex), um::Error);
}

// The normal term: samples on the plane z = 0 of a flat grid whose normals lean toward +x turn
// its faces toward +x (against the distance term, which keeps them flat); without normalWeight
// nothing moves (the samples are on the surface).
TEST(DecimateFit, NormalTermTurnsFacesTowardTheSampleNormals)
{
  std::vector<Vec3> samples;
  for (int j = 0; j <= 40; ++j)
    for (int i = 0; i <= 40; ++i)
      samples.emplace_back(i / 40.0, j / 40.0, 0.0);
  um::FitExtras ex;
  ex.sampleNormals.assign(samples.size(), Vec3(0.2, 0, 1).normalized());
  um::FitOptions fo;
  fo.iterations = 10;
  const um::TriangleMesh flat = umtest::grid(4, 4, 1.0, 1.0, [](double, double) { return 0.0; });
  um::TriangleMesh off = flat;
  um::fitToPoints(off, samples, {}, {}, fo, ex);
  for (std::size_t v = 0; v < flat.points.size(); ++v)
    EXPECT_LT((off.points[v] - flat.points[v]).norm(), 1e-12) << v;
  // Mean x of the unit face normals after the fit with a normal weight.
  const auto lean = [&](double w)
  {
    um::TriangleMesh on = flat;
    fo.normalWeight = w;
    const um::FitResult r = um::fitToPoints(on, samples, {}, {}, fo, ex);
    EXPECT_GT(r.moved, 0u);
    double x = 0;
    for (const um::Tri& t : on.triangles)
    {
      const Vec3 n = umtest::faceNormal(on, t).normalized();
      EXPECT_GT(n.z(), 0.9);
      x += n.x();
    }
    return x / double(on.triangles.size());
  };
  const double l1 = lean(1), l4 = lean(4);
  std::printf("mean x of the face normals: weight 1 %.4f, 4 %.4f (samples' %.4f)\n", l1, l4,
    Vec3(0.2, 0, 1).normalized().x());
  EXPECT_GT(l1, 0.02);
  EXPECT_GT(l4, l1 + 0.01);
  EXPECT_LT(l4, 0.2);
  um::TriangleMesh on = flat;
  ex.sampleNormals.resize(3);
  EXPECT_THROW(um::fitToPoints(on, samples, {}, {}, fo, ex), um::Error);
}

namespace
{
// The cube [-1,1]^3, 24 x 24 quads a face, its 12 edges as feature lines, the faces roughened
// along their normals (the edges stay exact), and IsFeature-like marks on the points near the
// edges.
struct FeatureCube
{
  um::TriangleMesh mesh = umtest::subdividedCube(24);
  std::vector<std::array<std::int32_t, 2>> edges;
  std::vector<std::uint8_t> mask;
  FeatureCube()
  {
    const auto planes = [](const Vec3& p)
    {
      int k = 0;
      for (int a = 0; a < 3; ++a)
        k += std::abs(std::abs(p[a]) - 1) < 1e-12;
      return k;
    };
    std::vector<int> k(mesh.points.size());
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
      k[v] = planes(mesh.points[v]);
    for (const um::Tri& t : mesh.triangles)
      for (int j = 0; j < 3; ++j)
      {
        const std::int32_t a = t[j], b = t[(j + 1) % 3];
        if (a < b && k[a] >= 2 && k[b] >= 2 && planes(0.5 * (mesh.points[a] + mesh.points[b])) == 2)
          edges.push_back({ a, b });
      }
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> noise(-0.01, 0.01);
    mask.assign(mesh.points.size(), 0);
    for (std::size_t v = 0; v < mesh.points.size(); ++v)
    {
      Vec3& p = mesh.points[v];
      int near = 0;
      for (int a = 0; a < 3; ++a)
        near += std::abs(p[a]) > 1 - 0.2;
      mask[v] = near >= 2;
      if (k[v] != 1)
        continue;
      for (int a = 0; a < 3; ++a)
        if (std::abs(std::abs(p[a]) - 1) < 1e-12)
          p[a] += noise(rng);
    }
  }
  um::DecimateOptions options(int fit) const
  {
    um::DecimateOptions opt;
    opt.penalty = um::FeaturePenalty::Lines;
    opt.featureEdges = edges;
    opt.featureMask = mask;
    opt.targetReduction = 0.95;
    opt.fitIterations = fit;
    return opt;
  }
};
} // namespace

// Line vertices are constraints: the fit moves the other vertices and leaves them bitwise
// where the collapses put them (on their lines).
TEST(DecimateFit, LineVerticesStayInTheFit)
{
  const FeatureCube c;
  ASSERT_EQ(c.edges.size(), 12u * 24u);
  const um::DecimateResult plain = um::decimate(c.mesh, c.options(0));
  const um::DecimateResult fit = um::decimate(c.mesh, c.options(3));
  ASSERT_GT(plain.lineVertices, 0u);
  ASSERT_GT(fit.fitMoved, 0u);
  expectSameConnectivityNoFlip(plain, fit);
  std::set<std::int32_t> onLine;
  for (const auto& e : c.edges)
  {
    onLine.insert(e[0]);
    onLine.insert(e[1]);
  }
  std::size_t lineOut = 0, movedOff = 0;
  for (std::size_t i = 0; i < fit.mesh.points.size(); ++i)
  {
    if (onLine.count(plain.sourceA[i]) && onLine.count(plain.sourceB[i]))
    {
      ++lineOut;
      EXPECT_EQ(fit.mesh.points[i], plain.mesh.points[i]) << i; // bitwise
    }
    else
      movedOff += fit.mesh.points[i] != plain.mesh.points[i];
  }
  EXPECT_GT(lineOut, 8u);
  EXPECT_GT(movedOff, 0u);
}

// fitFeatureWeight: the marked input points come closer to the output than with equal weights;
// the result is bitwise the same for 1 and 2 threads, with the normal term too.
TEST(DecimateFit, FeatureWeightAndNormalTermSameForAnyThreadCount)
{
  const FeatureCube c;
  um::DecimateOptions a = c.options(3), b = c.options(3);
  a.fitFeatureWeight = 1;
  b.fitFeatureWeight = 4;
  const um::DecimateResult ra = um::decimate(c.mesh, a), rb = um::decimate(c.mesh, b);
  ASSERT_EQ(ra.mesh.triangles, rb.mesh.triangles);
  um::TriangleMesh marked;
  for (std::size_t v = 0; v < c.mesh.points.size(); ++v)
    if (c.mask[v])
      marked.points.push_back(c.mesh.points[v]);
  const double da = meanDistance(marked, ra.mesh), db = meanDistance(marked, rb.mesh);
  std::printf("marked points to the output: weight 1 %.6g, weight 4 %.6g\n", da, db);
  EXPECT_LT(db, da);
  for (const double normalWeight : { 0.0, 0.2 })
  {
    um::DecimateOptions o1 = b, o2 = b;
    o1.fitNormalWeight = o2.fitNormalWeight = normalWeight;
    o1.threads = 1;
    o2.threads = 2;
    const um::DecimateResult r1 = um::decimate(c.mesh, o1), r2 = um::decimate(c.mesh, o2);
    ASSERT_EQ(r1.mesh.triangles, r2.mesh.triangles);
    ASSERT_EQ(r1.mesh.points.size(), r2.mesh.points.size());
    for (std::size_t i = 0; i < r1.mesh.points.size(); ++i)
      ASSERT_EQ(r1.mesh.points[i], r2.mesh.points[i]) << normalWeight << " " << i; // bitwise
  }
}
