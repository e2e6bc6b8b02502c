// DecimateCost::LindstromTurk on meshes made in code: a closed sphere (volume, manifoldness, no
// flips, thread-count independence), a flat open grid (boundary and volume constraints keep
// its area and plane exactly) and thin hairpin ribbons (every vertex on the boundary: the
// placement stays inside the input's box). LT with FeaturePenalty::Lines is in
// TestDecimateLines.cxx.
#include "umDecimate.h"
#include "umDecimateTestUtil.h"

#include <gtest/gtest.h>

#include <algorithm>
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
  opt.fitIterations = 0; // LT's own placements (volume kept); the final fit is tested apart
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

// A strip one triangle wide along a half-turn spiral that narrows, with a small wobble in z:
// every vertex is on the boundary, and the boundary chain at a pair turns back on itself near
// the ends, as the trimmed ribbons of a district's coarse levels do. `k` varies the length,
// radius and width.
um::TriangleMesh hairpinRibbon(int k)
{
  um::TriangleMesh m;
  const int n = 30 + 3 * k;
  const double turn = 1.0 + 0.05 * k, radius = 10.0 + k, width = 0.3 + 0.05 * k;
  for (int i = 0; i <= n; ++i)
  {
    const double t = static_cast<double>(i) / n, a = M_PI * turn * t;
    const Vec3 dir(std::cos(a), std::sin(a), 0);
    const Vec3 c = radius * (1 - 0.4 * t) * dir + Vec3(0, 0, 0.5 * std::sin(7 * t + k));
    m.points.push_back(c + 0.5 * width * dir);
    m.points.push_back(c - 0.5 * width * dir);
  }
  for (int i = 0; i < n; ++i)
  {
    const int a = 2 * i;
    m.triangles.push_back({ a, a + 1, a + 2 });
    m.triangles.push_back({ a + 1, a + 3, a + 2 });
  }
  return m;
}

// How far the farthest point of `out` lies outside the axis-aligned box of `in` (0: inside).
double outsideBox(const um::TriangleMesh& out, const um::TriangleMesh& in)
{
  Vec3 lo = in.points[0], hi = in.points[0];
  for (const auto& p : in.points)
  {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  double worst = 0;
  for (const auto& p : out.points)
    worst = std::max(worst, (lo - p).cwiseMax(p - hi).cwiseMax(Vec3::Zero()).norm());
  return worst;
}
} // namespace

TEST(DecimateLindstromTurk, HairpinRibbonsStayInsideTheirBox)
{
  // Decimated hard with the defaults (lazy LT): before boundary placements were confined to
  // their region's box, ribbon 6 put a vertex 4.1 m outside its input's box (the ribbon is
  // 0.6 m wide), ribbons 7-10 0.5-2.8 m, and none of the 12 stayed inside.
  for (int k = 0; k < 12; ++k)
  {
    const um::TriangleMesh in = hairpinRibbon(k);
    um::DecimateOptions opt;
    opt.fitIterations = 0; // the collapses' placements; the fit moves points after them
    opt.targetReduction = 0.95;
    const um::DecimateResult r = um::decimate(in, opt);
    EXPECT_LT(r.mesh.triangles.size(), in.triangles.size() / 4) << "ribbon " << k;
    EXPECT_LE(outsideBox(r.mesh, in), 1e-9) << "ribbon " << k;
    EXPECT_EQ(umtest::edgeStats(r.mesh).nonManifold, 0u) << "ribbon " << k;
  }
}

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
